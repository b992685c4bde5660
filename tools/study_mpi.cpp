// `mpirun -n N quakerail study STUDY.xml`: the same study across MPI ranks.
// Rank 0 reads and checks the study, owns the table and the coordinator, and
// runs runs on its own worker thread(s) too; every other rank asks rank 0 for
// one run at a time and sends back its row (dynamic load balancing: a rank
// that finishes early gets the next run). Only rank 0's main thread calls MPI
// on rank 0 (MPI_THREAD_FUNNELED).
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "common/error.hpp"
#include "study/runner.hpp"
#include "study/study.hpp"
#include "study_command.hpp"

namespace quakerail::tools {
namespace {
namespace fs = std::filesystem;

enum Tag : int { kReady = 1, kResult = 2, kRun = 3, kStop = 4 };

void send(int to, Tag tag, const std::string& text) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive(int from, int tag, MPI_Status& status) {
  MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
  int size = 0;
  MPI_Get_count(&status, MPI_CHAR, &size);
  std::string text(static_cast<size_t>(size), '\0');
  MPI_Recv(text.data(), size, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

std::vector<scene::Override> overrides_of(const StudyCommand& c) {
  std::vector<scene::Override> out;
  for (const auto& s : c.sets) out.push_back(scene::parse_override(s));
  return out;
}

int worker_rank(const StudyCommand& c) {
  const study::Study s = study::read_study(c.study_file, overrides_of(c));
  send(0, kReady, "");
  while (true) {
    MPI_Status status;
    const std::string text = receive(0, MPI_ANY_TAG, status);
    if (status.MPI_TAG == kStop) return 0;
    const study::RunSpec spec = study::spec_from_json(text);
    send(0, kResult, study::to_json(study::execute(s, spec)));
  }
}

std::string output_directory(const StudyCommand& c) {
  return c.out.empty() ? (fs::path("runs") / fs::path(c.study_file).stem()).string() : c.out;
}

int coordinator_rank(const StudyCommand& c, const study::Study& s, study::Table& table, int ranks) {
  const auto start = std::chrono::steady_clock::now();
  const std::string out = output_directory(c);
  study::Coordinator coordinator(s, table);
  if (!c.quiet)
    coordinator.on_record = [](const study::RunRecord& r, long done, long) {
      std::fprintf(stderr, "run %ld: %s%s (%ld done)\n", r.index, r.status.c_str(), r.derailed() ? ", derailed" : "",
                   done);
    };
  const int jobs = c.jobs > 0 ? c.jobs : 1;
  std::vector<std::thread> local;
  for (int w = 0; w < jobs; ++w)
    local.emplace_back([&] {
      while (std::optional<study::RunSpec> spec = coordinator.acquire()) coordinator.finish(study::execute(s, *spec));
    });
  std::deque<int> idle;
  int running = ranks - 1;  // ranks not yet told to stop
  while (running > 0) {
    bool progressed = false;
    int flag = 0;
    MPI_Status status;
    while (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status) == MPI_SUCCESS && flag) {
      const std::string text = receive(status.MPI_SOURCE, status.MPI_TAG, status);
      if (status.MPI_TAG == kResult) coordinator.finish(study::record_from_json(text));
      idle.push_back(status.MPI_SOURCE);
      progressed = true;
    }
    while (!idle.empty()) {
      bool over = false;
      std::optional<study::RunSpec> spec = coordinator.try_acquire(over);
      if (spec) {
        send(idle.front(), kRun, study::to_json(*spec));
      } else if (over) {
        send(idle.front(), kStop, "");
        --running;
      } else {
        break;  // nothing to hand out until a result comes in
      }
      idle.pop_front();
      progressed = true;
    }
    if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  for (auto& t : local) t.join();
  study::StudyOutcome o = coordinator.outcome();
  if (const auto error = coordinator.error()) {
    if (error->where().file != table.path()) table.finish(o.records);
    throw *error;
  }
  o.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o.workers = jobs + ranks - 1;
  study::write_results(s, out, table, o, "mpi");
  std::cout << "study " << s.name << ": " << o.records.size() << " runs (" << o.executed << " run now, " << o.reused
            << " from the table), " << o.failed << " failed, " << o.derailed << " derailed; " << o.wall_time << " s on "
            << ranks << " MPI rank(s), " << o.workers << " worker(s)\nresults: " << out << "/table.csv\n";
  return o.failed > 0 ? 1 : 0;
}

}  // namespace

int run_study_mpi(const StudyCommand& c) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int code = 0;
  // Rank 0 checks the input and opens the table; the others start only if both are good.
  study::Study s;
  std::unique_ptr<study::Table> table;
  int go = 1;
  if (rank == 0) {
    try {
      s = study::read_study(c.study_file, overrides_of(c));
      study::validate(s);
      study::check_plan(s, output_directory(c));
      table = std::make_unique<study::Table>((fs::path(output_directory(c)) / "table.csv").string(), s);
    } catch (const InputError& e) {
      std::cerr << e.what() << "\n";
      go = 0;
    }
  }
  MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!go) {
    MPI_Finalize();
    return rank == 0 ? 2 : 0;
  }
  try {
    code = rank == 0 ? coordinator_rank(c, s, *table, ranks) : worker_rank(c);
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    code = 2;
  } catch (const std::exception& e) {
    std::cerr << "quakerail: rank " << rank << ": " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}

}  // namespace quakerail::tools

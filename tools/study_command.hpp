#pragma once
// `quakerail study` (parameter studies on local threads or MPI ranks) and
// `quakerail plot-study` (the limit diagram through matplotlib).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace quakerail::tools {

struct StudyCommand {
  std::string study_file;
  std::string out;  ///< default runs/<study file stem>
  int jobs = 0;     ///< 0: all cores (local), 1 per rank under MPI
  std::vector<std::string> sets;
  bool quiet = false;
};

struct PlotStudyCommand {
  std::string directory;
  std::string out;  ///< default DIR/figures
  std::string bound;  ///< optional reference line (SI), e.g. g·b0/h_G
  std::string bound_label = "quasi-static bound";
};

CLI::App* add_study_command(CLI::App& app, StudyCommand& command);
CLI::App* add_plot_study_command(CLI::App& app, PlotStudyCommand& command);

/// True when this process was started by mpirun/mpiexec (OpenMPI, PMI, PMIx).
bool launched_by_mpi();
/// Exit codes as `quakerail run`: 0, 1 (a run failed), 2 (bad input).
int run_study(const StudyCommand& command);
int run_plot_study(const PlotStudyCommand& command);

/// The MPI runner (tools/study_mpi.cpp): rank 0 coordinates; every rank runs.
int run_study_mpi(const StudyCommand& command);

}  // namespace quakerail::tools

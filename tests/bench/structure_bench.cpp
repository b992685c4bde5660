// Modal analysis time of viaduct-like structures (RC rigid-frame blocks of beams
// and shells) of about 10 000 and 100 000 DOF: assembly, then the 50 lowest modes
// by shift-invert Lanczos (Spectra) on a sparse LDLᵀ factorisation.
#include <benchmark/benchmark.h>

#include "structure/generators.hpp"
#include "structure/modal.hpp"

namespace qs = quakerail::structure;

namespace {

qs::ViaductParameters viaduct(int blocks, int slab_per_span, int across) {
  qs::ViaductParameters p;
  p.blocks = blocks;
  p.slab_elements_per_span = slab_per_span;
  p.slab_elements_across = across;
  p.wall_elements_high = 2;
  return p;
}

void run(benchmark::State& state, const qs::ViaductParameters& parameters) {
  const qs::StructureModel model = qs::make_viaduct(parameters);
  for (auto _ : state) {
    const qs::AssembledSystem system = qs::assemble(model);
    const qs::ModalBasis basis = qs::modal_analysis(system, {.mode_count = 50});
    benchmark::DoNotOptimize(basis.frequencies.data());
    state.counters["dof"] = system.dofs.equation_count;
    state.counters["f1_hz"] = basis.frequencies(0);
    state.counters["f50_hz"] = basis.frequencies(basis.mode_count() - 1);
  }
}

void BM_ViaductModes10k(benchmark::State& state) { run(state, viaduct(9, 4, 8)); }
void BM_ViaductModes100k(benchmark::State& state) { run(state, viaduct(30, 8, 16)); }

void BM_ViaductAssembly100k(benchmark::State& state) {
  const qs::StructureModel model = qs::make_viaduct(viaduct(30, 8, 16));
  for (auto _ : state) {
    const qs::AssembledSystem system = qs::assemble(model);
    benchmark::DoNotOptimize(system.stiffness.nonZeros());
    state.counters["dof"] = system.dofs.equation_count;
  }
}

}  // namespace

BENCHMARK(BM_ViaductModes10k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ViaductAssembly100k)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ViaductModes100k)->Unit(benchmark::kMillisecond)->Iterations(1);

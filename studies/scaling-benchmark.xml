<?xml version="1.0"?>
<!-- The study used to measure scaling (tools/bench_study.sh): 16 runs of the
     paper's excitation at 300 km/h, 2 s each, amplitudes from 0.5 to 4.25 m/s^2
     (the larger ones derail, so the runs differ in cost as in a real study). -->
<study name="scaling-benchmark" description="16 runs for runs-per-minute measurements">
  <scene file="../scenes/paper-excitation-stiff.xml"/>
  <!-- docs/performance.md's runs-per-minute were measured with the modal solver. -->
  <set path="solver.method" value="modal"/>
  <set path="solver.duration" value="2 s"/>
  <parameter name="amplitude" path="excitation.lateral.sine.amplitude" from="0.5 m/s^2" to="4.25 m/s^2" step="0.25 m/s^2"/>
  <metrics list="first-derailment-time peak-derailment-coefficient peak-d_y"/>
</study>

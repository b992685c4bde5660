<?xml version="1.0"?>
<!-- Six short runs (amplitude × frequency) for the study tests. -->
<study name="tiny-sweep">
  <scene file="../../../scenes/paper-excitation-stiff.xml"/>
  <set path="solver.duration" value="1.2 s"/>
  <set path="output.rate" value="200 Hz"/>
  <parameter name="amplitude" path="excitation.lateral.sine.amplitude" values="0.5 m/s^2, 6 m/s^2, 9 m/s^2"/>
  <parameter name="frequency" path="excitation.lateral.sine.frequency" from="1 Hz" to="2 Hz" count="2"/>
  <metrics list="first-derailment-time first-derailment-wheel peak-derailment-coefficient peak-d_y simulated-time"/>
  <stop first-derailment="true"/>
</study>

<?xml version="1.0"?>
<!-- Bisection of the critical amplitude at two frequencies, coarse, for the study tests. -->
<study name="tiny-search">
  <scene file="../../../scenes/paper-excitation-stiff.xml"/>
  <set path="excitation.lateral.sine.waves" value="2"/>
  <set path="solver.duration" value="3 s"/>
  <set path="output.rate" value="200 Hz"/>
  <parameter name="frequency" path="excitation.lateral.sine.frequency" values="1 Hz, 2 Hz"/>
  <search name="amplitude" path="excitation.lateral.sine.amplitude" lower="0.5 m/s^2" upper="12 m/s^2" tolerance="1.5 m/s^2"/>
  <stop first-derailment="true" after-excitation="0.5 s"/>
</study>

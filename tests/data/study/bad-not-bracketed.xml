<?xml version="1.0"?>
<!-- 0.6 m/s^2 does not derail the car: the bracket does not bracket. -->
<study name="bad-not-bracketed">
  <scene file="../../../scenes/paper-excitation-stiff.xml"/>
  <set path="excitation.lateral.sine.waves" value="1"/>
  <set path="solver.duration" value="1.2 s"/>
  <set path="output.rate" value="200 Hz"/>
  <search path="excitation.lateral.sine.amplitude"
          lower="0.5 m/s^2"
          upper="0.6 m/s^2" tolerance="0.05 m/s^2"/>
  <stop first-derailment="true"/>
</study>

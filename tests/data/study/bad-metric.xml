<?xml version="1.0"?>
<study name="bad-metric">
  <scene file="../../../scenes/paper-excitation-stiff.xml"/>
  <parameter path="excitation.lateral.sine.amplitude" values="1 m/s^2"/>
  <metrics list="derailed peak-speed"/>
</study>

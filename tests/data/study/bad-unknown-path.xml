<?xml version="1.0"?>
<study name="bad-unknown-path">
  <scene file="../../../scenes/paper-excitation-stiff.xml"/>
  <parameter path="excitation.lateral.sine.amplitude" values="1 m/s^2, 2 m/s^2"/>
  <parameter path="excitation.vertical.sine.amplitude" values="1 m/s^2"/>
</study>

<?xml version="1.0"?>
<study name="bad-empty-range">
  <scene file="../../../scenes/paper-excitation-stiff.xml"/>
  <parameter path="excitation.lateral.sine.frequency"
             from="2 Hz" to="1 Hz" step="0.5 Hz"/>
</study>

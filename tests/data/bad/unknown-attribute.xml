<?xml version="1.0"?>
<scene name="bad">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="300 km/h" sped="3">
    <car/>
  </train>
  <track/>
  <solver duration="0.01 s"/>
</scene>

<?xml version="1.0"?>
<scenery name="bad">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="300 km/h">
    <car/>
  </train>
  <track/>
  <solver duration="0.01 s"/>
</scenery>

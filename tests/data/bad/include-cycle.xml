<?xml version="1.0"?>
<scene name="bad">
  <include file="include-cycle.xml"/>
  <train speed="300 km/h">
    <car/>
  </train>
  <track/>
  <solver duration="0.01 s"/>
</scene>

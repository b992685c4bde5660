<?xml version="1.0"?>
<scene name="no-mesh-rigid">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="right-wall" side="right"
                     lower="0 m" upper="2.4 m"/>
  </structure>
</scene>

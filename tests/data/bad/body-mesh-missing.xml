<?xml version="1.0"?>
<scene name="mesh-missing">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="right-wall" mesh="no-such-wall.obj" side="right"
                     lower="0 m" upper="2.4 m"/>
  </structure>
</scene>

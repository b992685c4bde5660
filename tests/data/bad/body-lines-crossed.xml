<?xml version="1.0"?>
<scene name="lines-crossed">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="right-wall" mesh="../../../meshes/viaduct_deck.obj" side="right"
                     lower="2.0 m" upper="1.0 m"/>
  </structure>
</scene>

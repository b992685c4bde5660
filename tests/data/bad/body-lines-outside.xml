<?xml version="1.0"?>
<scene name="lines-outside">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="right-wall" mesh="../../../meshes/viaduct_deck.obj" side="right"
                     lower="0 m" upper="3.5 m"/>
  </structure>
</scene>

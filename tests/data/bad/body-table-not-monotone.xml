<?xml version="1.0"?>
<scene name="table-not-monotone">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="right-wall" mesh="../../../meshes/viaduct_deck.obj" side="right"
                     lower="0 m" upper="2.4 m">
      <contact-law>
        <point deflection="0.02 m" force="20 kN"/>
        <point deflection="0.05 m" force="15 kN"/>
      </contact-law>
    </contact-surface>
  </structure>
</scene>

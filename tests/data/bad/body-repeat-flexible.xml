<?xml version="1.0"?>
<scene name="repeat-flexible">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="modal" modes="10">
    <viaduct blocks="1" spans-per-block="3" span="10 m" deck-width="4.4 m" column-spacing="3 m" wall-height="3 m"/>
    <contact-surface name="right-wall" side="right" repeat="30 m"
                     lower="0 m" upper="2.4 m"/>
  </structure>
</scene>

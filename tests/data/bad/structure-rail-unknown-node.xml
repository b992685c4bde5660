<?xml version="1.0"?>
<scene name="bad-structure">
  <include file="../../../scenes/vehicles/shinkansen.xml"/>
  <train speed="100 km/h"><car/></train>
  <track/>
  <structure kind="modal" modes="4">
    <material name="steel" youngs-modulus="210 GPa" density="7850 kg/m^3"/>
    <beam-section name="b" area="0.1 m^2" inertia-y="0.01 m^4" inertia-z="0.01 m^4" torsion-constant="0.02 m^4"/>
    <node id="1" x="0 m" z="-1 m"/>
    <node id="2" x="10 m" z="-1 m"/>
    <node id="3" x="20 m" z="-1 m"/>
    <beam nodes="1 2" material="steel" section="b"/>
    <beam nodes="2 3" material="steel" section="b"/>
    <support node="1"/>
    <support node="3"/>
    <rail-line nodes="1 2 9" offset-z="1 m"/>
  </structure>
  <solver duration="0.01 s"/>
</scene>

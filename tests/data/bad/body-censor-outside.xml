<?xml version="1.0"?>
<scene name="censor-outside">
  <vehicle name="box">
    <carbody mass="37.2 t" ixx="107.6 t*m^2" iyy="1426.8 t*m^2" izz="1402.7 t*m^2"
             cg-height="1.712 m" length="25 m" width="3.38 m" height="3.65 m">
      <censor-point name="C1" x="12.5 m" y="1.69 m" z="0 m"/>
      <censor-point name="C9" x="14 m" y="1.69 m" z="0 m"/>
    </carbody>
    <bogie mass="2.70 t" ixx="2.19 t*m^2" iyy="1.48 t*m^2" izz="2.70 t*m^2" cg-height="0.50 m" centre-distance="17.5 m"/>
    <wheelset mass="1.935 t" ixx="0.95 t*m^2" iyy="0.15 t*m^2" izz="0.95 t*m^2" wheelbase="2.5 m"/>
    <wheel/>
    <primary>
      <spring direction="z" stiffness="1.1 MN/m" lateral-offset="1.0 m" height="0.43 m"/>
      <spring direction="y" stiffness="15 MN/m" lateral-offset="1.0 m" height="0.43 m"/>
    </primary>
    <secondary>
      <spring direction="z" stiffness="0.2 MN/m" lateral-offset="1.23 m" height="0.86 m"/>
      <spring direction="y" stiffness="0.2 MN/m" lateral-offset="1.23 m" height="0.86 m"/>
    </secondary>
  </vehicle>
  <train speed="300 km/h"><car/></train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="right-wall" mesh="../../../meshes/viaduct_deck.obj" side="right"
                     lower="0 m" upper="2.4 m"/>
  </structure>
</scene>

<?xml version="1.0"?>
<!--
  Default vehicle: a representative Shinkansen-geometry car (one car, 31 DOF).

  Sources (see docs/model.md, "Default vehicle"):
    [CRH]  masses and inertias: a CRH-type high-speed car, Advances in Civil
           Engineering 2020, article 4515319, table 1.
    [HSC]  suspension: a generic high-speed car, Mathematical Problems in
           Engineering 2019, article 7163732, table 2.
    [SHK]  Shinkansen geometry: bogie centres 17.5 m, wheelbase 2.5 m, wheel
           radius 0.43 m, back-to-back 1360 mm, arc tread with a 70° flange.
    [ASM]  assumed where no public source fixed the value (marked below).
-->
<vehicle name="shinkansen" description="Representative Shinkansen-geometry car; parameters of MODEL.md §10">
  <carbody mass="37.2 t" ixx="107.6 t*m^2" iyy="1426.8 t*m^2" izz="1402.7 t*m^2"
           cg-height="1.712 m" length="25 m" width="3.38 m" height="3.65 m"/>               <!-- [CRH] -->
  <bogie mass="2.70 t" ixx="2.19 t*m^2" iyy="1.48 t*m^2" izz="2.70 t*m^2"
         cg-height="0.50 m" centre-distance="17.5 m"/>                                     <!-- [CRH], [SHK] -->
  <wheelset mass="1.935 t" ixx="0.95 t*m^2" iyy="0.15 t*m^2" izz="0.95 t*m^2"
            wheelbase="2.5 m"/>                                                            <!-- [CRH], [SHK] -->
  <wheel profile="shinkansen-arc" radius="0.43 m" back-to-back="1360 mm"/>                 <!-- [SHK] -->

  <!-- Primary suspension, per axle box (two per wheelset, 1.0 m either side). [HSC] -->
  <primary>
    <spring direction="x" stiffness="85 MN/m" lateral-offset="1.0 m" height="0.43 m"/>
    <spring direction="y" stiffness="15 MN/m" lateral-offset="1.0 m" height="0.43 m"/>
    <spring direction="z" stiffness="1.1 MN/m" lateral-offset="1.0 m" height="0.43 m"/>
    <damper direction="y" damping="10 kN*s/m" lateral-offset="1.0 m" height="0.43 m"/>
    <damper direction="z" damping="20 kN*s/m" lateral-offset="1.0 m" height="0.43 m"/>
  </primary>

  <!-- Secondary suspension, per bogie. Air springs 1.23 m either side, 0.852 m
       below the car body CG. [HSC]
       [CAL] MODEL.md §10 asks that the car's lower sway/roll mode lie near
       0.9–1.0 Hz and the upper roll near 1.8–2.0 Hz (RTRI's governing modes).
       With [HSC]'s 0.2 MN/m lateral air-spring stiffness and a 1.5 MN·m/rad
       anti-roll bar they come out at 0.59 and 1.02 Hz (`quakerail modes`). The
       two values below were raised to 0.7 MN/m and 12 MN·m/rad to place them at
       0.90 and 1.84 Hz; nothing else was adjusted, and no derailment result was
       used to choose them. -->
  <secondary>
    <air-spring lateral-offset="1.23 m" height="0.86 m"
                stiffness-x="0.2 MN/m" stiffness-y="0.7 MN/m" stiffness-z="0.2 MN/m"/>
    <damper direction="y" damping="30 kN*s/m" height="0.6 m"/>                              <!-- height [ASM] -->
    <damper direction="z" damping="10 kN*s/m" lateral-offset="1.23 m" height="0.86 m"/>
    <!-- Yaw dampers: Maxwell element, 1.35 m either side. [HSC] -->
    <maxwell-damper direction="x" series-stiffness="10 MN/m" damping="300 kN*s/m"
                    damping-after="20 kN*s/m" blowoff-force="3 kN" lateral-offset="1.35 m" height="0.6 m"/>
    <!-- Lateral bump stops [ASM] (MODEL.md §10: gap 30–40 mm) and anti-roll bar [CAL]. -->
    <stopper direction="y" gap="35 mm" stiffness="2 MN/m" height="0.6 m"/>
    <!-- Vertical stops of the air springs (rubber emergency springs reached at the end
         of the air spring's stroke). [ASM] -->
    <stopper direction="z" gap="40 mm" stiffness="5 MN/m" lateral-offset="1.23 m" height="0.86 m"/>
    <anti-roll-bar stiffness="12 MN*m/rad"/>                                               <!-- [CAL] -->
  </secondary>
</vehicle>

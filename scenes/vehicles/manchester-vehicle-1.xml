<?xml version="1.0"?>
<!--
  Vehicle 1 of the Manchester benchmarks: a passenger car with two two-axle
  bogies (docs/validation.md B2).

  Sources (every value below is tagged with one):
    [MB1]  S. D. Iwnicki, "Manchester benchmarks for rail vehicle simulation",
           Vehicle System Dynamics 30(3-4), 1998, pp. 295-313, and the book of
           the same title (Swets & Zeitlinger, 1999), vehicle 1 parameter
           table: masses, inertias, CG heights, wheel radius, wheelbase, bogie
           centres, suspension semi-spacing, stiffnesses and dampings.
           Primary values are per axle box, secondary values per bogie side.
    [EN]   S1002 wheel (EN 13715) on UIC60 rail canted 1:40, standard gauge:
           back-to-back 1360 mm, gauge 1435 mm and cant 1:40 are the track
           element's defaults.
    [ASM]  assumed where the benchmark's table, as used here, fixes no value:
           element heights, and the car body's size (geometry only).
  The benchmark's profiles are the MBench S1002 and UIC60 files (Manchester
  benchmark versions, github.com/eve70a/CONTACT, examples/), which the project
  does not ship; without them the wheel is the built-in arc tread. To run on
  the benchmark's contact, point the overrides vehicle[manchester-vehicle-1].wheel.file
  and track.rail.file of scenes/manchester-vehicle-1.xml at those two files
  (the set option, docs/scene-format.md).
  The parameter set above has no yaw dampers and no bump stops, so this file
  has none.
-->
<vehicle name="manchester-vehicle-1" description="Manchester benchmark vehicle 1 (Iwnicki 1998), docs/validation.md B2">
  <carbody mass="32000 kg" ixx="56800 kg*m^2" iyy="1970000 kg*m^2" izz="1970000 kg*m^2"
           cg-height="1.8 m" length="24 m" width="2.9 m" height="3.8 m"/>               <!-- [MB1]; size [ASM] -->
  <bogie mass="2615 kg" ixx="1722 kg*m^2" iyy="1476 kg*m^2" izz="3067 kg*m^2"
         cg-height="0.6 m" centre-distance="19 m"/>                                    <!-- [MB1] -->
  <wheelset mass="1813 kg" ixx="1120 kg*m^2" iyy="112 kg*m^2" izz="1120 kg*m^2"
            wheelbase="2.56 m"/>                                                       <!-- [MB1] -->
  <wheel radius="0.46 m" back-to-back="1360 mm"/>                                       <!-- radius [MB1], [EN] -->

  <!-- Primary suspension, per axle box, 1.0 m either side [MB1]; at the axle's
       height [ASM]. -->
  <primary>
    <spring direction="x" stiffness="31391 kN/m" lateral-offset="1.0 m" height="0.46 m"/>   <!-- [MB1] -->
    <spring direction="y" stiffness="3884 kN/m" lateral-offset="1.0 m" height="0.46 m"/>    <!-- [MB1] -->
    <spring direction="z" stiffness="1220 kN/m" lateral-offset="1.0 m" height="0.46 m"/>    <!-- [MB1] -->
    <damper direction="z" damping="4 kN*s/m" lateral-offset="1.0 m" height="0.46 m"/>       <!-- [MB1] -->
  </primary>

  <!-- Secondary suspension, per bogie side, 1.0 m either side [MB1]; 0.9 m
       above rail top, between the bogie's and the car body's CG [ASM]. -->
  <secondary>
    <air-spring lateral-offset="1.0 m" height="0.9 m"
                stiffness-x="160 kN/m" stiffness-y="160 kN/m" stiffness-z="430 kN/m"
                damping-y="32 kN*s/m" damping-z="20 kN*s/m"/>                               <!-- [MB1] -->
    <anti-roll-bar stiffness="940 kN*m/rad"/>                                               <!-- [MB1], per bogie -->
  </secondary>
</vehicle>

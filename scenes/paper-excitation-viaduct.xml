<?xml version="1.0"?>
<!-- The seed paper's excitation (lateral 1 Hz sine, 3.8 m/s^2, 5 waves, 300 km/h)
     with the car on a flexible viaduct instead of the stiff structure of
     paper-excitation-stiff.xml: a 300 m RC rigid-frame viaduct (ten blocks of
     three 10 m spans) whose lowest 200 modes move the rails. -->
<scene name="paper-excitation-viaduct" description="Paper excitation at 300 km/h on a flexible 300 m viaduct (200 modes)">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h" start="15 m">
    <car/>
  </train>
  <track/>
  <structure kind="modal" modes="200" damping="0.03">
    <viaduct blocks="10" spans-per-block="3" span="10 m" column-height="8 m"/>
    <monitor name="deck-block1" x="15 m" y="0 m" z="-0.6 m"/>
    <monitor name="deck-block3" x="75 m" y="0 m" z="-0.6 m"/>
  </structure>
  <excitation>
    <lateral>
      <sine frequency="1 Hz" amplitude="3.8 m/s^2" waves="5"/>
    </lateral>
  </excitation>
  <solver duration="3.4 s" time-step="1e-4 s"/>
  <output rate="1000 Hz"/>
</scene>

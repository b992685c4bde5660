<?xml version="1.0"?>
<!-- One car at 300 km/h on a 300 m RC rigid-frame viaduct (ten blocks of three
     10 m spans, 8 m columns, shell deck and side walls) during a synthetic
     earthquake: lateral Kanai–Tajimi motion on firm soil scaled to the El Centro
     1940 NS peak (0.319 g), its strong phase while the car is on the viaduct.
     The viaduct's lowest 200 modes are kept; the rails follow the deck.
     For the recorded El Centro motion replace <kanai-tajimi> with, e.g.,
     <record file="elcentro-1940-ns.dat" unit="g"/> (a file you supply). -->
<scene name="viaduct-earthquake" description="One car on a 300 m viaduct, synthetic El Centro-level lateral earthquake, 300 km/h">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h" start="15 m">
    <car/>
  </train>
  <track/>
  <structure kind="modal" modes="200" damping="0.03">
    <viaduct blocks="10" spans-per-block="3" span="10 m" column-height="8 m"/>
    <monitor name="deck-block1" x="15 m" y="0 m" z="-0.6 m"/>
    <monitor name="deck-block5" x="135 m" y="0 m" z="-0.6 m"/>
  </structure>
  <excitation>
    <lateral>
      <kanai-tajimi peak="0.319 g" duration="4 s" rise="0.5 s" strong-end="3 s" decay="1 Hz" seed="1940"/>
    </lateral>
  </excitation>
  <solver duration="3.4 s" time-step="1e-4 s"/>
  <output rate="500 Hz"/>
</scene>

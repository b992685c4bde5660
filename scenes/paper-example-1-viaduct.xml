<?xml version="1.0"?>
<!-- The seed paper's example 1 (§5.1) on a flexible structure: the car at
     300 km/h under the 1 Hz, 3.8 m/s^2, 5-wave lateral sine, on a 300 m RC
     rigid-frame viaduct (ten blocks of three 10 m spans) whose side walls are
     shells 0.2 m thick with their inner faces 2.10 m from the track centre and
     2.40 m above rail top, as the stiff walls of paper-example-1.xml. Γ is the
     walls' own inner faces between rail top (L1) and the wall top (L2): it
     moves with the viaduct's 200 lowest modes and the car body's blows load
     them. The run ends before the car leaves the viaduct. -->
<scene name="paper-example-1-viaduct" description="Paper example 1 on a flexible 300 m viaduct whose wall shells are the contact surfaces">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h" start="15 m">
    <car/>
  </train>
  <track/>
  <structure kind="modal" modes="200" damping="0.03">
    <viaduct blocks="10" spans-per-block="3" span="10 m" column-height="8 m" deck-width="4.4 m"
             column-spacing="3 m" slab-elements-across="6" wall-height="3 m" wall-elements-high="3"/>
    <contact-surface name="left-wall" side="left" lower="0 m" upper="2.40 m"/>
    <contact-surface name="right-wall" side="right" lower="0 m" upper="2.40 m"/>
    <monitor name="deck-block3" x="75 m" y="0 m" z="-0.6 m"/>
    <monitor name="left-wall-top-x200" x="200 m" y="2.2 m" z="2.4 m"/>
    <monitor name="right-wall-top-x200" x="200 m" y="-2.2 m" z="2.4 m"/>
  </structure>
  <excitation>
    <lateral>
      <sine frequency="1 Hz" amplitude="3.8 m/s^2" waves="5"/>
    </lateral>
  </excitation>
  <solver duration="3.4 s" time-step="1e-4 s"/>
  <output rate="1000 Hz"/>
</scene>

<?xml version="1.0"?>
<!-- The seed paper's example 1 (§5.1): one car at 300 km/h on a stiff
     structure with side walls, lateral 1 Hz sine of 3.8 m/s^2 for 5 waves from
     the base. Four censor points at the car body's corners at CG height (the
     default set: C1 front-left, C2 rear-left, C3 front-right, C4 rear-right).
     Walls: meshes/viaduct_deck.obj, inner faces at y = ±2.10 m, 2.40 m high
     above rail top (assumed, meshes/README.md); Γ is each inner face from rail
     top (L1 = 0) to the wall top (L2 = 2.40 m), repeated every 50 m deck
     segment. Contact law: the default table (docs/model-bodycontact.md). -->
<scene name="paper-example-1" description="Paper example 1: side walls, 1 Hz 3.8 m/s^2 5-wave lateral sine, 300 km/h">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h">
    <car/>
  </train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="left-wall" mesh="../meshes/viaduct_deck.obj" side="left"
                     lower="0 m" upper="2.40 m" repeat="50 m"/>
    <contact-surface name="right-wall" mesh="../meshes/viaduct_deck.obj" side="right"
                     lower="0 m" upper="2.40 m" repeat="50 m"/>
  </structure>
  <excitation>
    <lateral>
      <sine frequency="1 Hz" amplitude="3.8 m/s^2" waves="5"/>
    </lateral>
  </excitation>
  <solver duration="8 s" time-step="1e-4 s"/>
  <output rate="1000 Hz"/>
</scene>

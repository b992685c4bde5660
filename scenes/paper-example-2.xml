<?xml version="1.0"?>
<!-- The seed paper's example 2 (§5.2): as example 1, with an irregularity of
     the right wall towards the track of slope 1/200 along the rail. The paper
     gives neither where the lean starts nor how far it runs; assumed here: it
     starts at track position 0 (the car's centre at t = 0) and runs over one
     50 m deck segment, so the right wall stands 0.25 m closer to the track
     from x = 50 m on (clearance to the body side 0.16 m instead of 0.41 m). -->
<scene name="paper-example-2" description="Paper example 2: right wall leaning in at 1/200, 1 Hz 3.8 m/s^2 5-wave lateral sine, 300 km/h">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h">
    <car/>
  </train>
  <track/>
  <structure kind="rigid">
    <contact-surface name="left-wall" mesh="../meshes/viaduct_deck.obj" side="left"
                     lower="0 m" upper="2.40 m" repeat="50 m"/>
    <contact-surface name="right-wall" mesh="../meshes/viaduct_deck.obj" side="right"
                     lower="0 m" upper="2.40 m" repeat="50 m">
      <wall-irregularity slope="0.005" start="0 m" end="50 m"/>
    </contact-surface>
  </structure>
  <excitation>
    <lateral>
      <sine frequency="1 Hz" amplitude="3.8 m/s^2" waves="5"/>
    </lateral>
  </excitation>
  <solver duration="8 s" time-step="1e-4 s"/>
  <output rate="1000 Hz"/>
</scene>

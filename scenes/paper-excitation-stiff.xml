<?xml version="1.0"?>
<!-- The seed paper's excitation (§5.1/§5.2) on a stiff structure WITHOUT side
     walls: one car at 300 km/h, lateral 1 Hz sine of 3.8 m/s^2 for 5 waves from
     the base. The car derails; the walls and the car-body contact come with the
     paper's full examples. -->
<scene name="paper-excitation-stiff" description="Paper excitation (1 Hz, 3.8 m/s^2, 5 waves, lateral) at 300 km/h, rigid structure, no walls">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h">
    <car/>
  </train>
  <track/>
  <structure kind="rigid"/>
  <excitation>
    <lateral>
      <sine frequency="1 Hz" amplitude="3.8 m/s^2" waves="5"/>
    </lateral>
  </excitation>
  <solver duration="8 s" time-step="1e-4 s"/>
  <output rate="1000 Hz"/>
</scene>

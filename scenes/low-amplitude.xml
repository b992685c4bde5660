<?xml version="1.0"?>
<!-- The paper's excitation at a low amplitude (0.5 m/s^2): the car must stay on
     the rails. -->
<scene name="low-amplitude" description="1 Hz, 0.5 m/s^2, 5 waves, lateral, 300 km/h: no derailment">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h">
    <car/>
  </train>
  <track/>
  <structure kind="rigid"/>
  <excitation>
    <lateral>
      <sine frequency="1 Hz" amplitude="0.5 m/s^2" waves="5"/>
    </lateral>
  </excitation>
  <solver duration="8 s" time-step="1e-4 s"/>
  <output rate="1000 Hz"/>
</scene>

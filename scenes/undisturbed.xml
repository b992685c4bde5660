<?xml version="1.0"?>
<!-- One car running undisturbed at 300 km/h on straight, level, perfect track
     with a rigid structure: every wheel must carry its share of the weight and
     nothing lateral may happen (validation B3). -->
<scene name="undisturbed" description="One car at 300 km/h on perfect straight track, no excitation">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h">
    <car/>
  </train>
  <track/>
  <structure kind="rigid"/>
  <solver duration="10 s" time-step="1e-4 s"/>
  <output rate="200 Hz"/>
</scene>

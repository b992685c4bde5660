<?xml version="1.0"?>
<!-- The Manchester benchmarks' vehicle 1 (scenes/vehicles/manchester-vehicle-1.xml)
     running undisturbed on straight, level, perfect track with a rigid
     structure: for `quakerail modes` and `quakerail stability` on that car
     (docs/validation.md B2). The speed is a running speed for the analysis,
     not one of the benchmark's cases. -->
<scene name="manchester-vehicle-1" description="Manchester benchmark vehicle 1 on perfect straight track, no excitation">
  <include file="vehicles/manchester-vehicle-1.xml"/>
  <train speed="200 km/h">
    <car/>
  </train>
  <track>
    <rail profile="jis60"/>
  </track>
  <structure kind="rigid"/>
  <solver duration="5 s" time-step="1e-4 s"/>
  <output rate="200 Hz"/>
</scene>

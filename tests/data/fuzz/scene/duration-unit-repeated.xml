<?xml version="1.0"?>
<scene name="seed" description="units of every kind">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="83.3 m/s"><car/><car/></train>
  <track/>
  <structure kind="rigid"/>
  <excitation>
    <lateral><sine frequency="1 Hz" amplitude="0.4 g" waves="2" start="0.1 s"/></lateral>
    <vertical><sine frequency="2 Hz" amplitude="10 cm/s^2" waves="1"/></vertical>
  </excitation>
  <solver duration="1 s s" time-step="0.1 ms"/>
  <output rate="500 Hz"/>
</scene>

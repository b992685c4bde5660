<?xml version="1.0"?>
<scene name="seed" description="units of every kind">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="83.3 m/s"><car/><car/></train>
  <track/>
  <structure kind="rigid"/>
  <excitation>
    <late
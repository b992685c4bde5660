<?xml version="1.0"?>
<!-- The rigid-body engine where the small-angle kinematics stop: the paper's
     1 Hz lateral wave at 6 m/s^2 (instead of 3.8) on a stiff structure without
     walls. The car derails within the first second, its wheels land on the
     slab and the car body rolls beyond 10° on its suspension. Bullet with
     rotated attachment and contact points (bullet-kinematics="large-rotation");
     the modal solver's rows are linear in the angles and do not hold there. -->
<scene name="bullet-large-roll" description="Paper wave at 6 m/s^2, rigid structure, no walls: derailment and car body roll beyond 10° (Bullet, large rotations)">
  <include file="vehicles/shinkansen.xml"/>
  <train speed="300 km/h">
    <car/>
  </train>
  <track/>
  <structure kind="rigid"/>
  <excitation>
    <lateral>
      <sine frequency="1 Hz" amplitude="6 m/s^2" waves="5"/>
    </lateral>
  </excitation>
  <solver method="bullet" bullet-kinematics="large-rotation" duration="8 s" time-step="1e-4 s"/>
  <output rate="1000 Hz"/>
</scene>

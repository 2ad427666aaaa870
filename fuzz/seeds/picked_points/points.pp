<!DOCTYPE PickedPoints>
<PickedPoints>
 <DocumentData>
  <DateTime time="16:00:00" date="2024-01-01"/>
  <User name="u"/>
  <DataFileName name="cow.obj"/>
  <templateName name=""/>
 </DocumentData>
 <point x="0.1" y="-2e-3" z="3" name="nose" active="1"/>
 <point name='tail' z='1' y='2' x='3'/>
 <point x="1" y="1" z="1" name="off" active="0"/>
</PickedPoints>

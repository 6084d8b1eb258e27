<scenario name="commas">
  <world mjcf="../models/mjcf/worlds/office.xml"/>
  <noise><sonar dead="1,2" stuck="3, 4"/><bumper dead_panels="0,9"/></noise>
</scenario>

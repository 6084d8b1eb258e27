<sweep>
  <scenario file="maze.xml"/>
  <seeds values="1, 3, 7-9"/>
  <vary path="noise.sonar.dead" values="0 3, 5, 1 2 4"/>
</sweep>

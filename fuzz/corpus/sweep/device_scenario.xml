<sweep>
  <scenario file="/dev/zero"/>
  <seeds values="1"/>
</sweep>

<sweep>
  <scenario file="."/>
  <seeds values="1"/>
</sweep>

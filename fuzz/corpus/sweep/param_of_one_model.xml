<sweep>
  <scenario file="default.xml"/>
  <seeds values="1"/>
  <vary path="model.name" values="curiosity, null, frontier"/>
  <set path="model.params.fear_gain" value="2"/>
</sweep>

<scenario>
  <world map="../scenarios"/>
</scenario>

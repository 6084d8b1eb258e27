<scenario>
  <world mjcf="/dev/zero"/>
</scenario>

<scenario><world map="../models/mjcf/maps/simple_rooms.yaml"/><model name="random"/><run duration_s="1e9"/></scenario>

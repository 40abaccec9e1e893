# A world whose scene does not parse (test/world_bridge_bad_input.test).
world:
  scene: bad_scene.xml
  firefly_parameters: ../../config/firefly.yaml
  vehicles: [firefly1]

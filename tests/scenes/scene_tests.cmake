# One line a scene test: kolsky_scene_test(NAME <test> SCENE <scene>)
kolsky_scene_test(NAME analyze_shpb_synthetic SCENE analyze_shpb)

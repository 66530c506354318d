# One line a scene test: kolsky_scene_test(NAME <test> SCENE <scene>)

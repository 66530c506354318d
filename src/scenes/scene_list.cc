#include <kolsky/scenes/scene.h>

// Each scene header is included only when its modules are built (see
// src/scenes/scenes.cmake); the table lists what this executable has.
#if KOLSKY_HAVE_SCENE_bar_wave
#  include <kolsky/scenes/bar_wave.h>
#endif
#if KOLSKY_HAVE_SCENE_dem_lattice
#  include <kolsky/scenes/dem_lattice.h>
#endif
#if KOLSKY_HAVE_SCENE_specimen
#  include <kolsky/scenes/specimen.h>
#endif
#if KOLSKY_HAVE_SCENE_shpb
#  include <kolsky/scenes/shpb.h>
#endif
#if KOLSKY_HAVE_SCENE_brazilian
#  include <kolsky/scenes/brazilian.h>
#endif
#if KOLSKY_HAVE_SCENE_analyze_shpb
#  include <kolsky/scenes/analyze_shpb.h>
#endif

namespace kolsky::scenes
{
  const std::vector<SceneInfo> &scene_list()
  {
    static const std::vector<SceneInfo> scenes = {
#if KOLSKY_HAVE_SCENE_shpb
      {"shpb", "split Hopkinson pressure bar: FEM bars coupled to the grain-based DEM disc", make_shpb_scene},
#endif
#if KOLSKY_HAVE_SCENE_brazilian
      {"brazilian", "static Brazilian test: the grain-based disc between platens, quasi-static (no bars)",
       make_brazilian_scene},
      {"uniaxial_compression",
       "static uniaxial compression of a grain-based block between platens: E, nu and UCS (no bars)",
       make_uniaxial_compression_scene},
#endif
#if KOLSKY_HAVE_SCENE_bar_wave
      {"bar_wave", "one FEM bar, a stress pulse and gauges, checked against the theory of its model",
       make_bar_wave_scene},
#endif
#if KOLSKY_HAVE_SCENE_dem_lattice
      {"dem_lattice", "a bonded DEM packing or lattice loaded by platens or a velocity pulse", make_dem_lattice_scene},
#endif
#if KOLSKY_HAVE_SCENE_analyze_shpb
      {"analyze_shpb", "three-wave analysis of recorded SHPB gauge signals (CSV), as `kolsky analyze-shpb`",
       make_analyze_shpb_scene},
#endif
#if KOLSKY_HAVE_SCENE_specimen
      {"specimen", "builds a grain-based specimen (packing, grains, bonds) and saves it", make_specimen_scene},
#endif
    };
    return scenes;
  }

  const SceneInfo *find_scene(const std::string &name)
  {
    for (const SceneInfo &s : scene_list())
      if (s.name == name)
        return &s;
    return nullptr;
  }
} // namespace kolsky::scenes

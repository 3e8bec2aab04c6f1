//! Every bundled scene's animation tables (its `[scene]` included) are valid animation
//! settings, and the ripple and whirlpool scenes name their kind.

use waveslice_bake::animation::{AnimationSettings, SceneKind};
use waveslice_mps::scene::Scene;

fn settings(name: &str) -> AnimationSettings {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes").join(name);
    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    AnimationSettings::from_table(scene.animation, name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn bundled_scenes_have_valid_animation_settings() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    for entry in std::fs::read_dir(&dir).expect("scenes/ exists") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            settings(&path.file_name().unwrap().to_string_lossy());
        }
    }
}

#[test]
fn the_ripple_and_whirlpool_scenes_name_their_kind() {
    for name in ["ripple.toml", "ripple-small.toml"] {
        let s = settings(name);
        assert_eq!(s.scene.kind, SceneKind::Ripple, "{name}");
        assert_eq!(s.scene.scene().angles_deg(), &[15.0, -15.0], "{name}");
    }
    for name in ["whirlpool.toml", "whirlpool-small.toml"] {
        let s = settings(name);
        assert_eq!(s.scene.kind, SceneKind::Whirlpool, "{name}");
        assert_eq!(
            (s.slices.count, s.noise.cutoff, s.noise.beta, s.sampling.fluctuation),
            (128, 64.0, 2.5, 0.4)
        );
    }
}

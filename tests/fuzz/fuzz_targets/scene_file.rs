//! Any text as a scene file: parsing and validation (the `[simulation]` ranges, the setup,
//! the particle budget) and then the animation tables (`[mesh]` … `[scene]`) must accept it or
//! return an error, never panic or allocate what the text asks for.
#![no_main]

use libfuzzer_sys::fuzz_target;
use waveslice_bake::animation::AnimationSettings;
use waveslice_mps::scene::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(scene) = Scene::from_toml_str(text, "fuzz.toml") else { return };
    if let Ok(settings) = AnimationSettings::from_table(scene.animation.clone(), "fuzz.toml") {
        let _ = settings.validate();
    }
});

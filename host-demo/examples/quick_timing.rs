//! Scratch timing of one animation step (criterion benches are the real measurement).
use std::time::Instant;
use waveslice::animation::AnimationSettings;
use waveslice::bake::{NoiseGrid, bake};
use waveslice::synthetic::SyntheticWave;
use waveslice_core::fixed::types::U16F16;
use waveslice_core::{Animator, Blob, Settings};

fn main() {
    let wave = SyntheticWave::default();
    let frames = wave.frames();
    let mut settings = AnimationSettings::default();
    settings.sampling.speed = Some(12.0);
    let (t, k) = (16usize, 256usize);
    let noise: Vec<f64> = (0..t * k).map(|i| ((i * 7919 % 1000) as f64 / 500.0 - 1.0)).collect();
    let (bytes, report) =
        bake(&frames, &wave.scales(), &settings, NoiseGrid { rows: t, slices: k, values: &noise }).unwrap();
    println!("{report:?}");
    let blob = Blob::new_checked(&bytes[..]).unwrap();
    let mut a = Box::new(Animator::<128, 128, 256>::new(blob, Settings::from_blob(&blob)).unwrap());
    let mut field = Box::new([[0i16; 128]; 128]);
    let iters = 2000;
    let start = Instant::now();
    let mut sum = 0i64;
    for i in 0..iters {
        a.set_clock(U16F16::from_bits(i * 1234));
        a.fill(&mut field);
        sum += field[5][7] as i64;
    }
    let el = start.elapsed();
    let s2 = Instant::now();
    for i in 0..iters {
        a.set_clock(U16F16::from_bits(i * 1234));
    }
    println!("set_clock {:?}", s2.elapsed() / iters);
    let s3 = Instant::now();
    for _ in 0..iters {
        a.fill(&mut field);
        sum += field[3][3] as i64;
    }
    println!("fill {:?}", s3.elapsed() / iters);
    println!(
        "per frame {:?} (sum {sum}), size_of {}",
        el / iters,
        std::mem::size_of::<Animator<128, 128, 256>>()
    );
}

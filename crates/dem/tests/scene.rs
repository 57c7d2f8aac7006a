//! Scenes: the shipped ones load, bad ones are refused by key and range, and a tiny scene
//! fills, mixes and resumes bit-identically.

use dem::engine::liquid::cap_share;
use dem::io::folder::RunFolder;
use dem::mixer::run::MixRun;
use dem::mixer::scene::Scene;
use dem::{Particles, V3};
use std::path::{Path, PathBuf};

/// The largest overlap among all pairs of `p`, relative to the smaller radius, with its
/// contact point midway between the two surfaces [m] (0 and the origin without contacts): a
/// pass of its own over every pair, not the pair list.
fn peak_of(p: &Particles) -> (f64, V3) {
    let mut peak = (0.0, V3::zeros());
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let d = p.pos[j] - p.pos[i];
            let overlap = (p.radius[i] + p.radius[j] - d.norm()) / p.radius[i].min(p.radius[j]);
            if overlap > peak.0 {
                let n = d.normalize();
                let point = 0.5 * (p.pos[i] + n * p.radius[i] + p.pos[j] - n * p.radius[j]);
                peak = (overlap, point);
            }
        }
    }
    peak
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../data/scenes/{name}.toml"))
}

#[test]
fn shipped_scenes_load() {
    const KINDS: [&str; 3] = ["paper", "paper-sector", "quick"];
    for rpm in [36, 108, 216] {
        for kind in KINDS {
            let s = Scene::load(&shipped(&format!("{kind}-dry-{rpm}rpm"))).unwrap();
            assert_eq!(s.species.len(), 2);
            assert!(s.dt() > 0.0);
            // no gap shrinks below the beads (issue 26; the old quick scenes' tip gap was 0.8
            // mm, under one additive diameter): the tip gap and the floor clearance hold more
            // than two filler beads stacked, 2.5 diameters
            let filler_d = 2.0 * s.species[0].radius_mm;
            let tip_gap = s.vessel.radius_mm - s.impeller.tip_radius_mm;
            assert!(
                tip_gap >= 2.5 * filler_d,
                "{kind} {rpm} rpm: tip gap {tip_gap} mm"
            );
            let floor = s.impeller.floor_clearance_mm;
            assert!(
                floor >= 2.5 * filler_d,
                "{kind} {rpm} rpm: floor gap {floor} mm"
            );
        }
    }
    // every wet scene is its dry twin plus a [liquid] table (the series of the paper's Figs.
    // 9-12: both angles at 36/108/216 rpm, and 1/2.5/5 wt % at 108 rpm)
    for kind in KINDS {
        let mut wet = Vec::new();
        for rpm in [36, 108, 216] {
            for theta in [0, 60] {
                wet.push((rpm, theta, 5.0, format!("{kind}-wet-{rpm}rpm-theta{theta}")));
            }
        }
        for (w, tag) in [(1.0, "1wt"), (2.5, "2.5wt")] {
            wet.push((108, 0, w, format!("{kind}-wet-108rpm-theta0-{tag}")));
        }
        for (rpm, theta, loading, name) in wet {
            let w = Scene::load(&shipped(&name)).unwrap();
            let l = w.liquid.clone().expect("a [liquid] table");
            assert_eq!(l.contact_angle_deg, [0.0, f64::from(theta)], "{name}");
            assert_eq!(l.loading_wt_percent, [loading, 0.0], "{name}");
            let wetting = w.wetting().unwrap().expect("wet");
            // the wall bridges Eqs. 18-19 give at this loading are inside their fits'
            // domains, checked in each model's own volume scale
            let domains = w.bridge_domains();
            let walls: Vec<String> = dem::mixer::domain::uncovered(&domains, &wetting)
                .into_iter()
                .filter(|m| m.contains("–wall"))
                .collect();
            assert!(walls.is_empty(), "{name}: {walls:?}");
            let dry = Scene::load(&shipped(&format!("{kind}-dry-{rpm}rpm"))).unwrap();
            assert_eq!(strip(&w), strip(&dry), "{name} differs from its dry twin");
        }
    }
    for rpm in [36, 108, 216] {
        let p = Scene::load(&shipped(&format!("paper-dry-{rpm}rpm"))).unwrap();
        let s = Scene::load(&shipped(&format!("paper-sector-dry-{rpm}rpm"))).unwrap();
        let q = Scene::load(&shipped(&format!("quick-dry-{rpm}rpm"))).unwrap();
        // the sector is the whole vessel's scene but for its angle: one blade's share
        assert_eq!((p.copies(), s.copies()), (1, 3), "{rpm} rpm");
        let whole = |s: &Scene| {
            let mut w = strip(s);
            w.vessel.sector_deg = 360.0;
            w
        };
        assert_eq!(whole(&s), whole(&p), "paper-sector-dry-{rpm}rpm");
        // the quick scenes keep the Froude number ω²R/g at the tip: rpm² × radius within 0.1 %
        let fr = |s: &Scene| s.omega().powi(2) * s.impeller.tip_radius_mm;
        assert!((fr(&q) / fr(&s) - 1.0).abs() < 1e-3, "{rpm} rpm");
    }
}

/// A scene without its name, description and `[liquid]` table.
fn strip(s: &Scene) -> Scene {
    Scene {
        name: String::new(),
        description: String::new(),
        liquid: None,
        ..s.clone()
    }
}

/// The run scenes kept in `docs/results/` rerun from a clone: each loads from where it lies
/// and finds its fits files (named relative to it).
#[test]
fn kept_result_scenes_load_from_the_checkout() {
    fn scenes(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                scenes(&p, out);
            } else if p.file_name().is_some_and(|n| n == "scene.toml") {
                out.push(p);
            }
        }
    }
    let mut found = Vec::new();
    scenes(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/results"),
        &mut found,
    );
    assert!(found.len() > 10, "{found:?}");
    for p in found {
        let s = Scene::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        s.wetting()
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
}

/// Mikami et al.'s range is V_R = v/R³ ≤ 0.1 with R the sphere's radius: half the 5 wt %
/// film of a filler bead on a wall is V_R = ½·0.05·2.5·(4π/3) = 0.262 (Eqs. 18–19; 2500
/// and 1000 kg/m³), outside, and `meniscus mix` refuses it; at 1 wt % (0.052) it is inside.
#[test]
fn mikami_does_not_cover_a_filler_wall_bridge_at_5_wt_percent() {
    for (name, outside) in [
        ("quick-wet-108rpm-theta0", true),
        ("quick-wet-108rpm-theta0-1wt", false),
    ] {
        let text = std::fs::read_to_string(shipped(name)).unwrap();
        let text: String = text
            .lines()
            .filter(|l| !l.starts_with("wall_model"))
            .map(|l| format!("{l}\n"))
            .collect();
        let scene = Scene::parse(&text, &shipped(name), shipped(name).parent().unwrap()).unwrap();
        let wetting = scene.wetting().unwrap().unwrap();
        let domains = scene.bridge_domains();
        let filler = domains.iter().find(|d| d.pair == "filler–wall").unwrap();
        let v_r = filler.largest.v / filler.largest.r_i.powi(3);
        let loading = if outside { 5.0 } else { 1.0 };
        let expect = 0.5 * 0.01 * loading * 2.5 * 4.0 / 3.0 * std::f64::consts::PI;
        assert!((v_r / expect - 1.0).abs() < 1e-12, "{name}: V_R = {v_r}");
        let msgs = dem::mixer::domain::uncovered(&domains, &wetting);
        let named = msgs
            .iter()
            .any(|m| m.starts_with("filler–wall") && m.contains("v/R^3"));
        assert_eq!(named, outside, "{name}: {msgs:?}");
    }
}

/// A run folder holds what its scene needs: the fits files (with a table form's table) and
/// the mesh are copied beside its `scene.toml`, which names them relative to itself, so
/// that it loads from the folder alone, moved elsewhere, with the hash of the original
/// scene; two different files of one name keep two names.
#[test]
fn a_run_folder_is_self_contained() {
    let dir = std::env::temp_dir().join(format!("dem-bundle-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let fits = dir.join("shared/fits");
    std::fs::create_dir_all(&fits).unwrap();
    std::fs::copy(
        root.join("fits/wall-theta0.toml"),
        fits.join("wall-theta0.toml"),
    )
    .unwrap();
    // a table form and its table, under another folder, with a name the first file has
    let table = root.join("fits/paper-case-table.toml");
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    let t = std::fs::read_to_string(&table).unwrap();
    std::fs::write(other.join("wall-theta0.toml"), &t).unwrap();
    let csv: String = t
        .lines()
        .find_map(|l| l.strip_prefix("file = \""))
        .unwrap()
        .trim_end_matches('"')
        .into();
    std::fs::copy(root.join("fits").join(&csv), other.join(&csv)).unwrap();
    let wet = format!(
        "{}\n[liquid]\nsurface_tension_N_m = 0.073\ndensity_kg_m3 = 1000.0\n\
         contact_angle_deg = [0.0, 0.0]\nloading_wt_percent = [5.0, 0.0]\n\
         cross_model = \"../../other/wall-theta0.toml\"\nsame_model = \"mikami\"\n\
         wall_model = [\"../../shared/fits/wall-theta0.toml\", \"mikami\"]\n",
        tiny()
    );
    let scene_path = write(&dir.join("scenes/wet"), "wet.toml", &wet);
    let original = Scene::load(&scene_path).unwrap().hash();
    let out = dir.join("run");
    std::fs::create_dir_all(&out).unwrap();
    dem::io::bundle::keep_scene(&wet, &scene_path, &out, "scene.toml").unwrap();
    // moved, with the originals gone
    let moved = dir.join("elsewhere");
    std::fs::rename(&out, &moved).unwrap();
    for gone in ["shared", "other", "scenes"] {
        std::fs::remove_dir_all(dir.join(gone)).unwrap();
    }
    let copy = Scene::load(&moved.join("scene.toml")).unwrap();
    let l = copy.liquid.as_ref().unwrap();
    // the keys in order (cross_model first) take the names in order
    assert_eq!(l.cross_model, "fits/wall-theta0.toml");
    assert_eq!(
        l.wall_model,
        dem::mixer::scene::WallModel::PerSpecies(vec![
            "fits/wall-theta0-2.toml".into(),
            "mikami".into()
        ])
    );
    assert!(moved.join("fits").join(&csv).exists());
    assert!(copy.wetting().unwrap().is_some());
    assert_eq!(copy.hash(), original);
    // the hash follows the files' contents
    let f = moved.join("fits/wall-theta0-2.toml");
    let text = std::fs::read_to_string(&f).unwrap();
    std::fs::write(&f, text + "# edited\n").unwrap();
    assert_ne!(
        Scene::load(&moved.join("scene.toml")).unwrap().hash(),
        original
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A new run of `scene` from the settled bed at `settled`, writing into the folder `out`.
fn start(scene: Scene, settled: &Path, out: &Path) -> (MixRun, RunFolder) {
    let run = MixRun::start(scene, &mut std::fs::File::open(settled).unwrap()).unwrap();
    let folder = RunFolder::create(out, run.sim.liquid.is_some()).unwrap();
    (run, folder)
}

/// The 300-bead test scene (`tests/fixtures/tiny-scene.toml`).
fn tiny() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/tiny-scene.toml"),
    )
    .unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_scenes_name_the_key_and_range() {
    let dir = std::env::temp_dir().join(format!("dem-scene-{}", std::process::id()));
    let base = tiny();
    for (edit, expect) in [
        (
            base.replace("seed = 1", "seed = 1\ncolour = \"red\""),
            "colour",
        ),
        (base.replace("lid = true\n", ""), "lid"),
        (
            base.replace("radius_mm = 0.46", "radius_mm = -0.46"),
            "species.radius_mm = -0.46",
        ),
        (
            base.replace("tip_radius_mm = 8.4", "tip_radius_mm = 9.5"),
            "impeller.tip_radius_mm = 9.5",
        ),
        (
            base.replace("rayleigh_fraction = 0.2", "rayleigh_fraction = 0.9"),
            "time.rayleigh_fraction = 0.9",
        ),
        (
            base.replace("floor_clearance_mm = 1.28", "floor_clearance_mm = -1"),
            "floor_clearance_mm",
        ),
        (
            base.replace("blades = 3", "blades = 3\nspin_up_s = -0.1"),
            "impeller.spin_up_s = -0.1",
        ),
    ] {
        let p = write(&dir, "bad.toml", &edit);
        let e = Scene::load(&p).unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains(expect), "{e}");
        if expect.contains('=') {
            assert!(e.contains("valid range"), "{e}");
        }
    }
    // a bed that cannot fit its vessel: 1000 + 1000 beads are 3.67 cm³ of solid
    // (4π/3 (0.092³ + 0.046³) cm³ each pair), 5.73 cm³ at φ = 0.64, in a 9 x 14 mm cylinder of
    // π 0.9² 1.4 = 3.56 cm³: refused, naming the counts, both volumes and the key; 150 + 150
    // (0.55 cm³ solid, 0.86 at φ = 0.64) load
    let big = base.replace("count = 150", "count = 1000");
    let e = Scene::load(&write(&dir, "big.toml", &big))
        .unwrap_err()
        .to_string();
    for part in [
        "1000 filler + 1000 additive",
        "species.count",
        "3.7 cm³ of solid",
        "5.7 cm³ at a random close packing",
        "vessel.radius_mm = 9",
    ] {
        assert!(e.contains(part), "{part}: {e}");
    }
    assert!(Scene::load(&write(&dir, "fits.toml", &base)).is_ok());
    std::fs::remove_dir_all(&dir).ok();
}

/// Fill, then mix to the end in one go, or in two invocations with a resume: the same
/// particles bit for bit and the same time series, sampled on schedule and at the end.
#[test]
fn tiny_scene_fills_mixes_and_resumes_bit_identically() {
    let dir = std::env::temp_dir().join(format!("dem-mix-{}", std::process::id()));
    // a sampling interval that does not divide the mixing time (0.02 s)
    let text = tiny().replace("sample_every_s = 0.004", "sample_every_s = 0.0035");
    let scene_path = write(&dir, "tiny.toml", &text);
    let scene = Scene::load(&scene_path).unwrap();
    let settled = scene_path.with_extension("ckpt");
    {
        let s = dem::mixer::fill::fill(&scene, &mut |_| {}).unwrap();
        assert_eq!(s.particles().len(), 300);
        for x in &s.particles().pos {
            assert!(x.z > 0.0 && x.z < 0.014 && x.x.hypot(x.y) < 0.009, "{x:?}");
        }
        let mut f = std::fs::File::create(&settled).unwrap();
        s.checkpoint(&mut f).unwrap();
    }
    // the largest overlap at each step (time, max, contact point), by a pass of its own
    let mut each_step: Vec<(f64, f64, V3)> = vec![];
    let mut run_to = |out: &Path, split: bool| {
        let (mut r, mut folder) = start(Scene::load(&scene_path).unwrap(), &settled, out);
        if !split {
            let (o, x) = peak_of(r.sim.system.particles());
            each_step.push((0.0, o, x));
        }
        if split {
            let half = 0.5 * r.scene.time.mix_s;
            // stop right after the checkpoint at ~half time, as an interrupted run would
            while r.sim.system.time() < half {
                r.step(&mut folder).unwrap();
            }
            drop(r);
            (r, folder) = RunFolder::resume(Scene::load(&scene_path).unwrap(), out).unwrap();
        }
        while !r.done() {
            r.step(&mut folder).unwrap();
            if !split {
                let (o, x) = peak_of(r.sim.system.particles());
                each_step.push((r.sim.system.time(), o, x));
            }
        }
        r
    };
    let a = run_to(&dir.join("a"), false);
    let b = run_to(&dir.join("b"), true);
    assert_eq!(a.sim.system.particles(), b.sim.system.particles());
    let csv = |d: &str| std::fs::read_to_string(dir.join(d).join("mixing.csv")).unwrap();
    assert_eq!(csv("a"), csv("b"));
    // samples every 0.0035 s over 0.02 s, on the step grid: at 0, 0.0035, …, 0.0175 and at
    // the end (the step that reaches 0.02 − dt/2, `done`), 2.5 ms after the last
    let text = csv("a");
    let t: Vec<f64> = (text.lines().skip(1))
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(t.len(), 7, "{text}");
    let (end, dt) = (a.scene.time.mix_s, a.sim.system.dt());
    assert!((t[6] - end).abs() <= dt, "{text}");
    // the k-th sample is the step nearest k × 0.0035 s (half a step, and the clock's
    // round-off), not k rounded intervals, whose rounding adds up
    let every = a.scene.time.sample_every_s;
    for (k, t_k) in t[..6].iter().enumerate() {
        assert!(
            (t_k - k as f64 * every).abs() <= 0.5 * dt * (1.0 + 1e-9),
            "{text}"
        );
    }
    // a segment stopped at the third sample's time, as `meniscus mix --for-s 0.0105` does,
    // ends on that sample, and continued, it writes what the straight run wrote
    {
        let out = dir.join("c");
        let (mut r, mut folder) = start(Scene::load(&scene_path).unwrap(), &settled, &out);
        while r.sim.system.time() < 3.0 * every - 0.5 * dt {
            r.step(&mut folder).unwrap();
        }
        r.outputs_due(&mut folder).unwrap();
        let rows = csv("c").lines().count() - 1;
        assert_eq!(rows, 4, "{}", csv("c"));
        while !r.done() {
            r.step(&mut folder).unwrap();
        }
        assert_eq!(csv("c"), text);
    }
    // each row's peak_overlap_rel is the largest overlap of the steps since the row before,
    // its own included (the two computations differ in rounding only: 1e-12 of a radius),
    // and the peak_* cells say at which of those steps and where: the contact point's
    // height, distance from the axis and angle ahead of the blade behind it (3 blades at
    // 2πb/3, turned by ω t), to rounding (1e-9 mm, 1e-9 deg)
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let omega = a.scene.omega();
    let mut from = f64::NEG_INFINITY;
    for (row, &t_k) in text.lines().skip(1).zip(&t) {
        let cells: Vec<&str> = row.split(',').collect();
        let cell = |name: &str| -> f64 { cells[col(name)].parse().unwrap() };
        let expected = (each_step.iter())
            .filter(|(t, ..)| *t > from + 0.5 * dt && *t < t_k + 0.5 * dt)
            .fold(
                (0.0, 0.0, V3::zeros()),
                |m, s| if s.1 > m.1 { *s } else { m },
            );
        let peak = cell("peak_overlap_rel");
        assert!(
            (peak - expected.1).abs() < 1e-12,
            "at {t_k} s: {peak} against {expected:?}"
        );
        let (t_p, x) = (expected.0, expected.2);
        let ahead = (x.y.atan2(x.x) - omega * t_p).rem_euclid(std::f64::consts::TAU / 3.0);
        for (name, want, tol) in [
            ("peak_t_s", t_p, 0.5 * dt),
            ("peak_z_mm", 1e3 * x.z, 1e-9),
            ("peak_r_mm", 1e3 * x.x.hypot(x.y), 1e-9),
            ("peak_blade_angle_deg", ahead.to_degrees(), 1e-9),
        ] {
            let got = cell(name);
            assert!(
                (got - want).abs() <= tol,
                "at {t_k} s: {name} = {got} against {want}"
            );
        }
        from = t_k;
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A checkpoint resumes only intact and with its own scene: 8 bytes flipped inside it, or a
/// scene with another friction coefficient, are refused with a message that says which.
#[test]
fn checkpoints_refuse_damage_and_other_scenes() {
    let dir = std::env::temp_dir().join(format!("dem-ckpt-{}", std::process::id()));
    let scene_path = write(&dir, "tiny.toml", &tiny());
    let scene = Scene::load(&scene_path).unwrap();
    let settled = dir.join("tiny.ckpt");
    {
        let s = dem::mixer::fill::fill(&scene, &mut |_| {}).unwrap();
        s.checkpoint(&mut std::fs::File::create(&settled).unwrap())
            .unwrap();
    }
    let out = dir.join("run");
    let (mut r, mut folder) = start(scene, &settled, &out);
    // past the first checkpoint (every 0.005 s)
    while r.sim.system.time() < 0.006 {
        r.step(&mut folder).unwrap();
    }
    drop(r);
    let (resumed, _) = RunFolder::resume(Scene::load(&scene_path).unwrap(), &out).unwrap();
    assert!(resumed.sim.system.time() > 0.0);
    let other = write(
        &dir,
        "other.toml",
        &tiny().replace("particle_friction = 0.5", "particle_friction = 0.4"),
    );
    let refused = |scene: &Path| match RunFolder::resume(Scene::load(scene).unwrap(), &out) {
        Ok(_) => panic!("resumed with {}", scene.display()),
        Err(e) => e.to_string(),
    };
    let e = refused(&other);
    assert!(
        e.contains("another scene") && e.contains("checkpoint.bin"),
        "{e}"
    );
    let ck = out.join("checkpoint.bin");
    let mut bytes = std::fs::read(&ck).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid..mid + 8].iter_mut().for_each(|b| *b ^= 0xa5);
    std::fs::write(&ck, &bytes).unwrap();
    let e = refused(&scene_path);
    assert!(e.contains("checksum"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The tiny scene made wet (5 wt % water on the filler, the paper's models): liquid is
/// conserved to 1e-12 over the run, bridges form, and the run is the same bit for bit on 1
/// and 2 threads and across a resume (films and bridges are in the checkpoint).
#[test]
fn a_wet_run_conserves_liquid_and_resumes_bit_identically() {
    let dir = std::env::temp_dir().join(format!("dem-wet-{}", std::process::id()));
    let fits = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fits/paper-case-best.toml");
    let wet = format!(
        "{}\n[liquid]\nsurface_tension_N_m = 0.073\ndensity_kg_m3 = 1000.0\n\
         contact_angle_deg = [0.0, 60.0]\nloading_wt_percent = [5.0, 0.0]\n\
         cross_model = \"{}\"\nsame_model = \"mikami\"\n",
        tiny().replace("vtk_every_s = 0.0", "vtk_every_s = 0.01"),
        fits.display()
    );
    let scene_path = write(&dir, "wet.toml", &wet);
    let scene = Scene::load(&scene_path).unwrap();
    let settled = dir.join("wet.ckpt");
    {
        let s = dem::mixer::fill::fill(&scene, &mut |_| {}).unwrap();
        s.checkpoint(&mut std::fs::File::create(&settled).unwrap())
            .unwrap();
    }
    let run_to = |out: &Path, threads: usize, split: bool| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (mut r, mut folder) = start(Scene::load(&scene_path).unwrap(), &settled, out);
            let total0 = r.sim.liquid.as_ref().unwrap().total();
            let (mut formed, mut wall_formed) = (false, false);
            if split {
                while r.sim.system.time() < 0.5 * r.scene.time.mix_s {
                    r.step(&mut folder).unwrap();
                }
                drop(r);
                (r, folder) = RunFolder::resume(Scene::load(&scene_path).unwrap(), out).unwrap();
            }
            while !r.done() {
                r.step(&mut folder).unwrap();
                let l = r.sim.liquid.as_ref().unwrap();
                formed |= !l.bridges().is_empty();
                wall_formed |= !l.wall_bridges().is_empty();
                assert!(
                    (l.total() - total0).abs() <= 1e-12 * total0,
                    "liquid drifts"
                );
                assert!(l.film.iter().all(|&f| f >= 0.0), "a film went negative");
            }
            assert!(formed, "no bridge formed");
            assert!(wall_formed, "no wall bridge formed");
            r
        })
    };
    let a = run_to(&dir.join("a"), 1, false);
    let b = run_to(&dir.join("b"), 2, false);
    let c = run_to(&dir.join("c"), 2, true);
    assert_eq!(a.sim.system.particles(), b.sim.system.particles());
    assert_eq!(a.sim.system.particles(), c.sim.system.particles());
    let (la, lc) = (a.sim.liquid.unwrap(), c.sim.liquid.unwrap());
    assert_eq!(la.film, lc.film);
    assert_eq!(la.bridges(), lc.bridges());
    assert_eq!(la.wall_bridges(), lc.wall_bridges());
    let csv = |d: &str| std::fs::read_to_string(dir.join(d).join("liquid.csv")).unwrap();
    assert_eq!(csv("a"), csv("b"));
    assert_eq!(csv("a"), csv("c"));
    // the series holds the state after the first step, where the settled bed's bridges
    // form: t = one time step, no bridge at t = 0 and some after it
    let rows: Vec<Vec<f64>> = csv("a")
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let dt = a.sim.system.dt();
    assert_eq!((rows[0][0], rows[0][4]), (0.0, 0.0), "{:?}", rows[0]);
    assert!((rows[1][0] / dt - 1.0).abs() < 1e-12, "{:?}", rows[1]);
    assert!(rows[1][4] > 0.0 && rows[1][3] > 0.0, "{:?}", rows[1]);
    assert!(rows[2][0] > 1.5 * dt, "one first-step row: {:?}", rows[2]);
    // the shares with the bridges split by TF partition all the liquid (TF_i + TF_j = 1, a wall
    // bridge's all to its particle): they sum to 1 to rounding, and each is its films' share
    // at least, more by the bridges' share at most
    for r in &rows {
        assert!((r[9] + r[10] - 1.0).abs() < 1e-12, "{r:?}");
        for (films, with) in [(r[1], r[9]), (r[2], r[10])] {
            assert!(with >= films && with <= films + r[3] + 1e-15, "{r:?}");
        }
    }
    // the VTK frames carry each particle's liquid (film + half of its bridges): it adds up
    // to the total (to the rounding of 6-digit output, 1e-5 relative)
    let frames: Vec<_> = std::fs::read_dir(dir.join("a").join("vtk"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().contains("particles_"))
        .collect();
    // every 0.01 s over 0.02 s: at 0, 0.01 and the end
    assert_eq!(frames.len(), 3, "{frames:?}");
    let frame = frames.into_iter().max().unwrap();
    let text = std::fs::read_to_string(frame).unwrap();
    let at = text
        .find("SCALARS liquid_m3 double 1\nLOOKUP_TABLE default\n")
        .unwrap();
    let held: f64 = text[at..]
        .lines()
        .skip(2)
        .take(a.sim.system.particles().len())
        .map(|l| l.parse::<f64>().unwrap())
        .sum();
    assert!(text.contains("SCALARS liquid_wt_percent"));
    let total = la.total();
    assert!((held - total).abs() <= 1e-5 * total, "{held} vs {total}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Bad liquid input names the key, the value and the valid range (or the missing file).
#[test]
fn bad_liquid_input_names_the_key() {
    let dir = std::env::temp_dir().join(format!("dem-wet-bad-{}", std::process::id()));
    let wet = |angles: &str, loading: &str, model: &str| {
        format!(
            "{}\n[liquid]\nsurface_tension_N_m = 0.073\ndensity_kg_m3 = 1000.0\n\
             contact_angle_deg = {angles}\nloading_wt_percent = {loading}\n\
             cross_model = \"{model}\"\nsame_model = \"mikami\"\n",
            tiny()
        )
    };
    for (text, expect) in [
        (
            wet("[0.0, 95.0]", "[5.0, 0.0]", "mikami"),
            "liquid.contact_angle_deg = 95",
        ),
        (
            wet("[0.0, 60.0]", "[-1.0, 0.0]", "mikami"),
            "liquid.loading_wt_percent = -1",
        ),
        (wet("[0.0]", "[5.0, 0.0]", "mikami"), "one per species"),
        (
            wet("[0.0, 60.0]", "[5.0, 0.0]", "no/such/fits.toml"),
            "no/such/fits.toml",
        ),
        (wet("[0.0, 60.0]", "[5.0, 0.0]", "nonesuch"), "nonesuch"),
    ] {
        let p = write(&dir, "bad.toml", &text);
        let e = Scene::load(&p).unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains(expect), "{e}");
    }
    // the error is typed: the key, the value and the range as fields, the file with them
    let p = write(
        &dir,
        "bad.toml",
        &wet("[0.0, 95.0]", "[5.0, 0.0]", "mikami"),
    );
    match Scene::load(&p) {
        Err(dem::Error::OutOfRange {
            path,
            key,
            value,
            range,
        }) => {
            assert_eq!(
                (key.as_str(), value.as_str()),
                ("liquid.contact_angle_deg", "95")
            );
            assert_eq!((range.as_str(), path), ("[0, 90)", p));
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The bridge domains of a wet scene follow Eqs. 18–19 with its loading (the films computed
/// here from their definition, 5 wt % of a glass bead's mass as water), and no bridge of the
/// first step, formed from the bed's films before any rupture can hand liquid on, exceeds
/// its pair's largest volume (a film only shrinks by formations; 1e-12 relative: the
/// roundings of the two computations).
#[test]
fn bridge_domains_follow_eqs_18_19_and_bound_the_first_bridges() {
    let dir = std::env::temp_dir().join(format!("dem-domain-{}", std::process::id()));
    let fits = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fits/paper-case-best.toml");
    let wet = format!(
        "{}\n[liquid]\nsurface_tension_N_m = 0.073\ndensity_kg_m3 = 1000.0\n\
         contact_angle_deg = [0.0, 30.0]\nloading_wt_percent = [5.0, 0.0]\n\
         cross_model = \"{}\"\nsame_model = \"mikami\"\n",
        tiny(),
        fits.display()
    );
    let scene = Scene::load(&write(&dir, "wet.toml", &wet)).unwrap();
    let domains = scene.bridge_domains();
    let names: Vec<&str> = domains.iter().map(|d| d.pair.as_str()).collect();
    assert_eq!(
        names,
        [
            "filler–filler",
            "filler–additive",
            "additive–additive",
            "filler–wall",
            "additive–wall"
        ]
    );
    let (rf, ra) = (0.92e-3, 0.46e-3);
    let film = 0.05 * 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * rf * rf * rf / 1000.0;
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
    // filler–filler: two fresh films, each the cap an equal sphere sees
    assert!(close(
        domains[0].volume_m3[1],
        2.0 * film * cap_share(rf, rf)
    ));
    // filler–additive: the filler's cap of a small partner, and what the dry additive can
    // hold (one such bridge's liquid) on its cap of the big one
    let v_fa = film * cap_share(rf, ra);
    assert!(close(
        domains[1].volume_m3[1],
        v_fa + v_fa * cap_share(ra, rf)
    ));
    // the model sees it in r_ij units, r_ij = 2 rf ra/(rf + ra), the filler as i
    let r_ij = 2.0 * rf * ra / (rf + ra);
    assert!(close(
        domains[1].largest.v,
        domains[1].volume_m3[1] / r_ij.powi(3)
    ));
    assert_eq!(domains[1].largest.theta_j, 30f64.to_radians());
    // a wall takes half of a fresh film
    assert!(close(domains[3].volume_m3[1], 0.5 * film));
    // one step of the wet scene from its settled bed: every bridge within its largest volume
    let sys = dem::mixer::fill::fill(&scene, &mut |_| {}).unwrap();
    let mut liquid = scene.liquid(sys.particles()).unwrap().unwrap();
    let mut sys = sys;
    liquid.advance(&mut sys);
    let mut formed = 0;
    for d in &domains {
        if let Some([lo, hi]) = liquid.seen(d.kinds.0, d.kinds.1) {
            formed += 1;
            assert!(lo > 0.0 && hi <= d.largest.v * (1.0 + 1e-12), "{}", d.pair);
        }
    }
    assert!(formed >= 2, "bridges formed in {formed} pair classes only");
    std::fs::remove_dir_all(&dir).ok();
}

//! The Blender add-on (`blender/painterly_render`) in a real Blender: installed by
//! `blender/install.sh` into a scripts folder of its own, a scene built by
//! `tests/blender/make_scene.py` (several objects, a sun, a camera with its own lens, sensor
//! fit and shift, turned 1 degree between two frames) is rendered with `-E PAINTERLY` and
//! compared with Cycles' render of it: the objects' silhouettes (Pass Index), depth and
//! normals agree, the picture has strokes, the second frame keeps the first one's strokes, and
//! the scene a thousand times larger (unit scale 0.001) paints alike. Blender's own default
//! scene, through its glTF exporter, renders with `painterly render --model` and its light.
//!
//! Needs `blender` (Debian's 3.4.1 with python3-numpy) and a Python with pip and maturin for
//! install.sh (`PAINTERLY_PYTHON`, .ci/run's venv); without them it skips with the reason
//! (and fails under CI).

mod common;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A multilayer EXR as Blender writes it: channels by full name ("ViewLayer.IndexOB.X").
struct Exr {
    width: usize,
    channels: HashMap<String, Vec<f32>>,
}

impl Exr {
    fn read(path: &Path) -> Exr {
        use exr::prelude::*;
        let image = read_first_flat_layer_from_file(path)
            .unwrap_or_else(|e| panic!("{} does not read as EXR: {e}", path.display()));
        let layer = image.layer_data;
        let channels = layer
            .channel_data
            .list
            .into_iter()
            .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
            .collect();
        Exr {
            width: layer.size.width(),
            channels,
        }
    }

    fn get(&self, name: &str) -> &[f32] {
        self.channels.get(name).unwrap_or_else(|| {
            panic!(
                "no channel {name}; the file has {:?}",
                self.channels.keys().collect::<Vec<_>>()
            )
        })
    }

    /// A pass of the view layer.
    fn pass(&self, name: &str) -> &[f32] {
        self.get(&format!("ViewLayer.{name}"))
    }
}

fn run(cmd: &mut Command, what: &str) -> Output {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Blender and a Python that can build the module, or why not.
fn ready() -> Result<String, String> {
    let blender = Command::new("blender")
        .arg("--version")
        .output()
        .map_err(|_| "no blender on PATH (apt-get install blender python3-numpy)".to_string())?;
    let version = String::from_utf8_lossy(&blender.stdout)
        .lines()
        .next()
        .unwrap_or("")
        .to_string();
    let py = std::env::var("PAINTERLY_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(&py)
        .args(["-c", "import maturin, pip"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        return Err(format!(
            "{py} cannot import maturin and pip, which blender/install.sh needs (.ci/run sets PAINTERLY_PYTHON)"
        ));
    }
    Ok(version)
}

struct Setup {
    dir: PathBuf,
    scripts: PathBuf,
}

/// Blender in the background on its factory settings with the add-on, failing on a script's
/// error: before `--python` or `--python-expr`.
const FACTORY: &[&str] = &[
    "-b",
    "--factory-startup",
    "--addons",
    "painterly_render",
    "--python-exit-code",
    "1",
];

/// One install and one scene for the binary's tests; `None` (after saying why, or failing
/// under CI) without Blender or a Python to build the module.
fn setup() -> Option<&'static Setup> {
    static S: std::sync::OnceLock<Setup> = std::sync::OnceLock::new();
    match ready() {
        Ok(version) => Some(S.get_or_init(|| {
            println!("{version}");
            Setup::new()
        })),
        Err(reason) => {
            common::skip_or_fail(&reason);
            None
        }
    }
}

impl Setup {
    fn new() -> Setup {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = std::env::temp_dir().join(format!("painterly-blender-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let scripts = dir.join("scripts");
        let py = std::env::var("PAINTERLY_PYTHON").unwrap_or_else(|_| "python3".into());
        run(
            Command::new(root.join("blender/install.sh"))
                .arg(&scripts)
                .env("PYTHON", &py)
                .env("CARGO_TARGET_DIR", root.join("target")),
            "blender/install.sh",
        );
        let s = Setup { dir, scripts };
        s.blender(
            &[FACTORY, &["--python"]].concat(),
            &[
                root.join("tests/blender/make_scene.py").to_str().unwrap(),
                "--",
                s.dir.to_str().unwrap(),
            ],
            "make_scene.py",
        );
        s
    }

    /// Blender with the installed add-on on its path.
    fn blender(&self, args: &[&str], more: &[&str], what: &str) -> Output {
        let t = std::time::Instant::now();
        let out = run(
            Command::new("blender")
                .args(args)
                .args(more)
                .env("BLENDER_USER_SCRIPTS", &self.scripts)
                .current_dir(&self.dir),
            what,
        );
        println!("{what}: {:.1} s", t.elapsed().as_secs_f64());
        out
    }

    /// Renders `blend` with the painterly engine: `-f 1` or `-a`.
    fn painterly(&self, blend: &str, frames: &[&str]) {
        // Blender reads a relative path against $PWD, not the working folder.
        let path = self.dir.join(blend);
        self.blender(
            &[
                "-b",
                "--addons",
                "painterly_render",
                path.to_str().unwrap(),
                "-E",
                "PAINTERLY",
            ],
            frames,
            &format!("blender -b {blend} -E PAINTERLY {}", frames.join(" ")),
        );
    }

    fn exr(&self, name: &str) -> Exr {
        let p = self.dir.join(name);
        assert!(p.is_file(), "Blender did not write {}", p.display());
        Exr::read(&p)
    }

    /// `tests/blender/styles.py`'s plane painted in its case `case`: its EXR.
    fn styles(&self, case: &str) -> Exr {
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/blender/styles.py");
        self.blender(
            &[FACTORY, &["--python"]].concat(),
            &[
                script.to_str().unwrap(),
                "--",
                self.dir.to_str().unwrap(),
                case,
            ],
            &format!("styles.py {case}"),
        );
        self.exr(&format!("styles-{case}.exr"))
    }
}

/// Per-pixel agreement of two object-index passes over the pixels either covers.
fn label_agreement(a: &[f32], b: &[f32]) -> f64 {
    let union = a.iter().zip(b).filter(|(x, y)| **x > 0.0 || **y > 0.0);
    let (n, same) = union.fold((0usize, 0usize), |(n, s), (x, y)| {
        (n + 1, s + (x == y) as usize)
    });
    same as f64 / n.max(1) as f64
}

/// Intersection over union of the pixels where `a` and `b` hold `k`.
fn iou(a: &[f32], b: &[f32], k: f32) -> f64 {
    let (mut i, mut u) = (0usize, 0usize);
    for (x, y) in a.iter().zip(b) {
        i += (*x == k && *y == k) as usize;
        u += (*x == k || *y == k) as usize;
    }
    i as f64 / u.max(1) as f64
}

/// The strokes seen in a frame: (object's pass index, stroke id) of every pixel with one.
fn strokes(e: &Exr) -> HashSet<(u32, u32)> {
    let index = e.pass("IndexOB.X");
    let ids = e.pass("Stroke ID.X");
    index
        .iter()
        .zip(ids)
        .filter(|(_, s)| **s > 0.0)
        .map(|(i, s)| (*i as u32, *s as u32))
        .collect()
}

#[test]
fn blender_renders_with_painterly_as_cycles_sees_the_scene() {
    let Some(s) = setup() else { return };
    s.painterly("scene.blend", &["-f", "1"]);
    let first = s.exr("painterly_0001.exr");
    s.painterly("scene.blend", &["-a"]);
    let (p1, p2) = (s.exr("painterly_0001.exr"), s.exr("painterly_0002.exr"));
    let (c1, c2) = (s.exr("cycles_0001.exr"), s.exr("cycles_0002.exr"));
    assert_eq!(p1.width, 480);

    // The same frame from -f 1 and from -a: the add-on's state between frames changes nothing.
    assert_eq!(first.pass("Stroke ID.X"), p1.pass("Stroke ID.X"));

    for (frame, p, c) in [(1, &p1, &c1), (2, &p2, &c2)] {
        let (pi, ci) = (p.pass("IndexOB.X"), c.pass("IndexOB.X"));
        let agree = label_agreement(pi, ci);
        let per: Vec<String> = (1..=4)
            .map(|k| format!("{k}: {:.4}", iou(pi, ci, k as f32)))
            .collect();
        println!(
            "frame {frame}: object index agrees with Cycles on {:.3} % of the covered pixels; IoU per pass index {}",
            100.0 * agree,
            per.join(", ")
        );
        assert!(agree >= 0.95, "frame {frame}: silhouettes agree on {agree}");
        for k in 1..=4 {
            let v = iou(pi, ci, k as f32);
            assert!(v >= 0.95, "frame {frame}: object {k}'s IoU is {v}");
        }
    }

    // The torus's checker texture paints it in two colours (an untextured white torus would
    // be one Gooch ramp): its yellow squares redder than green, its green ones greener.
    let (r, g, index) = (
        p1.pass("Combined.R"),
        p1.pass("Combined.G"),
        p1.pass("IndexOB.X"),
    );
    let torus: Vec<usize> = (0..index.len()).filter(|&i| index[i] == 4.0).collect();
    let share = |f: &dyn Fn(usize) -> bool| {
        torus.iter().filter(|&&i| f(i)).count() as f64 / torus.len() as f64
    };
    let (yellow, green) = (
        share(&|i| r[i] > 1.15 * g[i]),
        share(&|i| g[i] > 1.15 * r[i]),
    );
    println!(
        "textured torus: {:.1} % of its pixels yellow, {:.1} % green",
        100.0 * yellow,
        100.0 * green
    );
    assert!(
        yellow > 0.1 && green > 0.1,
        "the torus's texture is missing"
    );

    // Depth and normals where both see the same object.
    let same: Vec<usize> = (0..p1.pass("IndexOB.X").len())
        .filter(|&i| {
            let (a, b) = (p1.pass("IndexOB.X")[i], c1.pass("IndexOB.X")[i]);
            a > 0.0 && a == b
        })
        .collect();
    let mut rel: Vec<f64> = same
        .iter()
        .map(|&i| {
            let (a, b) = (p1.pass("Depth.Z")[i] as f64, c1.pass("Depth.Z")[i] as f64);
            (a - b).abs() / b
        })
        .collect();
    rel.sort_by(f64::total_cmp);
    let dot = |i: usize| -> f64 {
        ["X", "Y", "Z"]
            .iter()
            .map(|c| {
                let n = format!("Normal.{c}");
                p1.pass(&n)[i] as f64 * c1.pass(&n)[i] as f64
            })
            .sum()
    };
    let aligned = same.iter().filter(|&&i| dot(i) > 0.95).count() as f64 / same.len() as f64;
    let median = rel[rel.len() / 2];
    println!(
        "depth: median relative difference from Cycles {median:.2e}; normals within 18 degrees of Cycles' on {:.1} % of pixels",
        100.0 * aligned
    );
    assert!(median < 1e-3, "depth differs from Cycles by {median}");
    assert!(aligned > 0.95, "normals agree on {aligned}");

    // Strokes, and how many of frame 1's are still there after the 1-degree turn.
    let (k1, k2) = (strokes(&p1), strokes(&p2));
    let painted = p1.pass("Stroke ID.X").iter().filter(|s| **s > 0.0).count() as f64
        / p1.pass("IndexOB.X").iter().filter(|i| **i > 0.0).count() as f64;
    let kept = k1.intersection(&k2).count() as f64 / k1.len() as f64;
    println!(
        "strokes: {} seen in frame 1 ({:.1} % of the objects' pixels under one), {} in frame 2; {:.1} % of frame 1's persist",
        k1.len(),
        100.0 * painted,
        k2.len(),
        100.0 * kept
    );
    assert!(k1.len() > 1000 && painted > 0.8, "too few strokes");
    assert!(kept >= 0.9, "only {kept} of frame 1's strokes persist");

    // A thousand times larger, in millimetres: the same picture.
    s.painterly("big.blend", &["-f", "1"]);
    let big = s.exr("big_0001.exr");
    let labels = label_agreement(big.pass("IndexOB.X"), p1.pass("IndexOB.X"));
    let kb = strokes(&big);
    let same_strokes = kb.intersection(&k1).count() as f64 / k1.len() as f64;
    let diff = ["R", "G", "B"]
        .iter()
        .map(|c| {
            let n = format!("Combined.{c}");
            let (a, b) = (big.pass(&n), p1.pass(&n));
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs() as f64)
                .sum::<f64>()
                / a.len() as f64
        })
        .sum::<f64>()
        / 3.0;
    println!(
        "x1000 at unit scale 0.001: labels agree on {:.3} %, {:.1} % of the strokes the same, mean |colour difference| {diff:.1e}",
        100.0 * labels,
        100.0 * same_strokes
    );
    assert!(labels > 0.999 && same_strokes > 0.99 && diff < 1e-3);
}

#[test]
fn blender_errors_are_said() {
    let Some(s) = setup() else { return };
    // An orthographic camera: the engine says what to change, and the render fails.
    let out = Command::new("blender")
        .args(FACTORY)
        .args([
            "--python-expr",
            "import bpy; s = bpy.context.scene; s.render.engine = 'PAINTERLY'; \
             bpy.data.cameras['Camera'].type = 'ORTHO'; bpy.ops.render.render()",
        ])
        .env("BLENDER_USER_SCRIPTS", &s.scripts)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "a render through an orthographic camera passed:\n{text}"
    );
    assert!(
        text.contains("camera 'Camera' is ortho: painterly renders through a perspective camera"),
        "{text}"
    );
}

#[test]
fn blenders_default_scene_renders_with_its_light() {
    let Some(s) = setup() else { return };
    let bin = env!("CARGO_BIN_EXE_painterly");
    let plain = run(
        Command::new(bin)
            .args(["render", "--model", "default.glb", "-o", "default.png"])
            .current_dir(&s.dir),
        "painterly render --model default.glb",
    );
    assert!(!String::from_utf8_lossy(&plain.stdout).contains("light:"));
    let lit = run(
        Command::new(bin)
            .args([
                "render",
                "--model",
                "default_lit.glb",
                "--camera",
                "0",
                "--width",
                "320",
                "--height",
                "180",
                "-o",
                "lit.png",
                "--aov",
                "lit.exr",
                "--aov-layers",
                "coverage",
            ])
            .current_dir(&s.dir),
        "painterly render --model default_lit.glb",
    );
    let text = String::from_utf8_lossy(&lit.stdout);
    println!("{text}");
    assert!(text.contains("light: the file's light 'Light'"), "{text}");
    // Its camera frames the cube as Blender's does.
    let ours = Exr::read(&s.dir.join("lit.exr"));
    let cycles = Exr::read(&s.dir.join("default_cycles.exr"));
    let a: Vec<f32> = ours
        .get("coverage")
        .iter()
        .map(|c| (*c > 0.5) as u8 as f32)
        .collect();
    let b: Vec<f32> = cycles
        .get("A")
        .iter()
        .map(|c| (*c > 0.5) as u8 as f32)
        .collect();
    let v = iou(&a, &b, 1.0);
    println!("the default cube through Blender's camera: IoU with Cycles' alpha {v:.4}");
    assert!(v > 0.95, "IoU {v}");
}

/// An object without a material is painted in Blender's default surface grey (0.8), as
/// Blender's engines show it: its Gooch tones are warm and cool greys (red equals green), not
/// painterly's ochre default (red well above green).
#[test]
fn objects_without_a_material_take_blenders_default_grey() {
    let Some(s) = setup() else { return };
    let script = format!(
        "import bpy; s = bpy.context.scene; s.render.engine = 'PAINTERLY'; \
         bpy.data.objects['Cube'].data.materials.clear(); \
         r = s.render; r.resolution_x, r.resolution_y, r.resolution_percentage = 320, 180, 100; \
         r.film_transparent = True; r.image_settings.file_format = 'OPEN_EXR_MULTILAYER'; \
         r.filepath = '{}'; bpy.ops.render.render(write_still=True)",
        s.dir.join("nomaterial").display()
    );
    s.blender(
        FACTORY,
        &["--python-expr", &script],
        "the default cube without its material",
    );
    let e = s.exr("nomaterial.exr");
    let (r, g, a) = (
        e.pass("Combined.R"),
        e.pass("Combined.G"),
        e.pass("Combined.A"),
    );
    let covered: Vec<usize> = (0..a.len()).filter(|&i| a[i] > 0.99).collect();
    assert!(covered.len() > 2000, "{} covered pixels", covered.len());
    let mean = |f: &dyn Fn(usize) -> f32| {
        covered.iter().map(|&i| f(i) as f64).sum::<f64>() / covered.len() as f64
    };
    let (red, green) = (mean(&|i| r[i]), mean(&|i| g[i]));
    println!("a cube without a material: mean linear red {red:.4}, green {green:.4}");
    assert!(
        (red - green).abs() < 0.05 * red.max(green),
        "red {red} and green {green}: not Blender's grey"
    );
}

#[test]
fn material_and_object_panels_and_a_painted_density_reach_the_render() {
    let Some(s) = setup() else { return };
    let render = |case: &str| s.styles(case);
    let ids = |case: &str| -> (Vec<f32>, usize) {
        let e = render(case);
        (e.pass("Stroke ID.X").to_vec(), e.width)
    };
    // The material's panel: density 0, no stroke.
    let (material, _) = ids("material");
    let painted = |v: &[f32]| v.iter().filter(|&&x| x > 0.0).count();
    assert_eq!(painted(&material), 0, "strokes on a material of density 0");
    // The object's panel over it: density 1, strokes everywhere on the plane.
    let (object, w) = ids("object");
    let h = object.len() / w;
    let columns = |v: &[f32], x0: usize, x1: usize| {
        (0..h)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| v[y * w + x] > 0.0)
            .count()
    };
    let (left, right) = (columns(&object, 0, w / 2), columns(&object, w / 2, w));
    println!(
        "the object's density over its material's: {left} and {right} stroke pixels left and right"
    );
    assert!(left > 5000 && right > 5000, "{left} {right}");
    // Painted 0 over x < 0 (the left half of the picture, the camera straight above): no
    // stroke there but those of the right half's edge reaching over: at most the half
    // diagonal of the largest stroke (15 px long, 0.45 wide, each up to 4/3 by the size
    // variance: 11.7 px), and a pixel for the centre's rounding.
    let (half, _) = ids("half");
    let far_left = columns(&half, 0, w / 2 - 13);
    let right = columns(&half, w / 2, w);
    println!("painted 0 over the left half: {far_left} stroke pixels there, {right} on the right");
    assert_eq!(far_left, 0, "strokes where the density map is 0");
    assert!(right > 5000, "{right}");
    // Two materials on one object: each part in its own material's style (the left's density
    // 0, the right's the scene's), as a glTF file's materials are split. The right part's
    // seeds reach its very edge (the painted map above ramps down over the edge's triangles),
    // so its strokes reach a little further over (15 px at most, seen; bleed is the scene's).
    let (split, _) = ids("split");
    let (left, far_left) = (columns(&split, 0, w / 2), columns(&split, 0, w / 2 - 20));
    let right = columns(&split, w / 2, w);
    println!(
        "two materials, the left's at density 0: {left} stroke pixels left ({far_left} past 20 px), {right} right"
    );
    assert!(far_left == 0 && right > 5000, "{left} {far_left} {right}");
    // The object's brush: the same strokes painted with another mask (which also moves the
    // stroke-id pass's owners, whose test is the brush's coverage).
    let (object_e, brush_e) = (render("object"), render("brush"));
    let (a, b) = (object_e.pass("Combined.R"), brush_e.pass("Combined.R"));
    let differ = a
        .iter()
        .zip(b)
        .filter(|(x, y)| (*x - *y).abs() > 0.02)
        .count();
    println!("the splatter brush over the bristle: {differ} pixels differ in red");
    assert!(differ > 2000, "{differ}");
}

#[test]
fn texture_paint_images_set_the_density_and_comb_the_flow() {
    let Some(s) = setup() else { return };
    let render = |case: &str| s.styles(case);
    // A density texture black over the left half of the plane's UVs (u along x): no stroke
    // there but those of the right half's edge reaching over (as the colour attribute's test).
    let e = render("texture");
    let (ids, w) = (e.pass("Stroke ID.X"), e.width);
    let columns = |x0: usize, x1: usize| {
        (0..ids.len())
            .filter(|i| (x0..x1).contains(&(i % w)) && ids[*i] > 0.0)
            .count()
    };
    let (far_left, right) = (columns(0, w / 2 - 13), columns(w / 2, w));
    println!(
        "a density texture 0 over the left half: {far_left} stroke pixels there, {right} on the right"
    );
    assert_eq!(far_left, 0, "strokes where the density texture is 0");
    assert!(right > 5000, "{right}");
    // A flow texture along v: each stroke's pixels lie along the picture's height, not its
    // width as they do along the UVs' u without it (the principal axis of each stroke's pixels).
    let axis = |e: &Exr| -> f64 {
        let (ids, w) = (e.pass("Stroke ID.X"), e.width);
        let mut by_id: HashMap<u32, Vec<(f64, f64)>> = HashMap::new();
        for (i, &id) in ids.iter().enumerate().filter(|(_, id)| **id > 0.0) {
            by_id
                .entry(id as u32)
                .or_default()
                .push(((i % w) as f64, (i / w) as f64));
        }
        let mut angles: Vec<f64> = (by_id.values().filter(|p| p.len() >= 12))
            .map(|p| {
                let n = p.len() as f64;
                let (mx, my) = p
                    .iter()
                    .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
                let (mut xx, mut yy, mut xy) = (0.0, 0.0, 0.0);
                for (x, y) in p {
                    xx += (x - mx) * (x - mx);
                    yy += (y - my) * (y - my);
                    xy += (x - mx) * (y - my);
                }
                (0.5 * (2.0 * xy).atan2(xx - yy)).to_degrees().abs()
            })
            .collect();
        angles.sort_by(f64::total_cmp);
        angles[angles.len() / 2]
    };
    let (along_u, combed) = (axis(&render("object")), axis(&render("flow")));
    println!(
        "median stroke axis from the picture's x: {along_u:.1} degrees along u, {combed:.1} with the flow texture along v"
    );
    assert!(along_u < 20.0 && combed > 70.0, "{along_u} {combed}");
}

#[test]
fn the_panels_paint_the_strokes_their_styles_paint_in_the_file_form() {
    let Some(s) = setup() else { return };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    s.blender(
        &[FACTORY, &["--python"]].concat(),
        &[
            root.join("tests/blender/routes.py").to_str().unwrap(),
            "--",
            s.dir.to_str().unwrap(),
        ],
        "routes.py",
    );
    let e = s.exr("routes-blender.exr");
    let blender = e.pass("Stroke ID.X").to_vec();
    let raw = |name: &str| -> Vec<f32> {
        let bytes = std::fs::read(s.dir.join(name)).unwrap();
        (bytes.chunks_exact(4))
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect()
    };
    let (python, control) = (raw("routes-python.f32"), raw("routes-control.f32"));
    assert_eq!(blender.len(), python.len());
    let differ = |a: &[f32], b: &[f32]| a.iter().zip(b).filter(|(x, y)| x != y).count();
    // Both materials painted: distinct strokes on each half, the broad ones larger (their
    // pixels per visible stroke).
    let w = e.width;
    let half = |x0: usize, x1: usize| -> (usize, usize) {
        let px: Vec<u32> = (0..blender.len())
            .filter(|i| (x0..x1).contains(&(i % w)) && blender[*i] > 0.0)
            .map(|i| blender[i] as u32)
            .collect();
        (px.iter().collect::<HashSet<_>>().len(), px.len())
    };
    let ((fine, fine_px), (broad, broad_px)) = (half(0, w / 2 - 20), half(w / 2 + 20, w));
    let size = |n: usize, px: usize| px as f64 / n.max(1) as f64;
    println!(
        "Blender's panels against the file form through Python: {} of {} stroke-id pixels differ \
         ({fine} strokes on the fine half, {:.1} px each; {broad} on the broad one, {:.1} px); \
         with the broad brush at 2 instead of 3, {} differ",
        differ(&blender, &python),
        blender.len(),
        size(fine, fine_px),
        size(broad, broad_px),
        differ(&blender, &control)
    );
    assert_eq!(
        differ(&blender, &python),
        0,
        "the panels' strokes are not the file form's"
    );
    assert!(
        differ(&blender, &control) > 1000,
        "the comparison cannot tell the styles apart"
    );
    assert!(fine > 100 && broad > 100, "{fine} {broad}");
    assert!(size(broad, broad_px) > 2.0 * size(fine, fine_px));
}

/// Stroke ids of an EXR's Stroke ID pass and the centroid of each one's pixels.
fn centroids(e: &Exr) -> HashMap<u32, (f64, f64)> {
    let w = e.width;
    let mut sums: HashMap<u32, (f64, f64, f64)> = HashMap::new();
    for (i, &s) in e.pass("Stroke ID.X").iter().enumerate() {
        if s > 0.0 {
            let c = sums.entry(s as u32).or_default();
            c.0 += (i % w) as f64;
            c.1 += (i / w) as f64;
            c.2 += 1.0;
        }
    }
    sums.into_iter()
        .map(|(k, (x, y, n))| (k, (x / n, y / n)))
        .collect()
}

/// A deforming column keeps its strokes: bent half a degree more between two frames (a
/// Simple Deform modifier), as many of frame 1's strokes persist (the same id, its pixels'
/// centroid within 3 px: the column's top moves about 2 px) as under a rigid turn of the same
/// half degree, and at least 95 % (1.8 % kept their id and place before the engine moved a
/// deforming mesh in place).
#[test]
fn a_deforming_mesh_keeps_its_strokes_in_blender() {
    let Some(s) = setup() else { return };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let kept = |case: &str| -> (f64, usize) {
        s.blender(
            &[FACTORY, &["--python"]].concat(),
            &[
                root.join("tests/blender/deform.py").to_str().unwrap(),
                "--",
                s.dir.to_str().unwrap(),
                case,
            ],
            &format!("deform.py {case}"),
        );
        let a = centroids(&s.exr(&format!("deform-{case}_0001.exr")));
        let b = centroids(&s.exr(&format!("deform-{case}_0002.exr")));
        let same = a
            .iter()
            .filter(|(k, (x, y))| b.get(k).is_some_and(|(u, v)| (x - u).hypot(y - v) <= 3.0))
            .count();
        (same as f64 / a.len() as f64, a.len())
    };
    let (bend, n) = kept("bend");
    let (flat, _) = kept("bend-flat");
    let (turn, _) = kept("turn");
    println!(
        "a column bent 0.5 degrees more: {:.1} % of {n} strokes persist ({:.1} % shaded flat); \
         turned 0.5 degrees rigidly: {:.1} %",
        100.0 * bend,
        100.0 * flat,
        100.0 * turn
    );
    assert!(n > 300, "{n} strokes");
    assert!(bend >= 0.95 && bend >= turn - 0.01, "{bend} against {turn}");
    // Flat faces keep their own vertices whatever their shape: the same mesh every frame.
    assert!(flat >= 0.95, "shaded flat: {flat}");
    // Held under load: 200 frames of the bending column, the resident memory flat after the
    // 20th (each frame moves the mesh in place: no upload piles up).
    let _ = std::fs::remove_file(s.dir.join("deform-load-rss.txt"));
    s.blender(
        &[FACTORY, &["--python"]].concat(),
        &[
            root.join("tests/blender/deform.py").to_str().unwrap(),
            "--",
            s.dir.to_str().unwrap(),
            "load",
        ],
        "deform.py load (200 frames)",
    );
    let rss: Vec<f64> = std::fs::read_to_string(s.dir.join("deform-load-rss.txt"))
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(rss.len(), 200);
    let growth = rss[199] / rss[19] - 1.0;
    println!(
        "200 frames of a deforming column: resident {:.0} MB at frame 20, {:.0} MB at frame 200 ({:+.1} %)",
        rss[19] / 1024.0,
        rss[199] / 1024.0,
        100.0 * growth
    );
    assert!(growth <= 0.05, "{growth}");
}

/// Blender's Rendered viewport shows painterly's picture: in Blender's GUI under xvfb-run,
/// the factory cube's 3D view in Rendered shading is captured (screen.screenshot_area) and
/// compared with the frame the engine painted for it; a change of a panel value (the brush
/// size) paints it again (a half-size frame first where the last full one was slow), and the
/// capture shows the new frame.
#[test]
fn the_rendered_viewport_shows_painterlys_picture_and_follows_the_panel() {
    let Some(s) = setup() else { return };
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        common::skip_or_fail("xvfb-run is missing (Debian's xvfb; .ci/run installs it)");
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = s.dir.join("viewport");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // A saved factory scene opens without the splash screen over the view.
    let start = dir.join("start.blend");
    s.blender(
        FACTORY,
        &[
            "--python-expr",
            &format!(
                "import bpy; bpy.ops.wm.save_as_mainfile(filepath={:?})",
                start.to_str().unwrap()
            ),
        ],
        "save the factory scene",
    );
    let t = std::time::Instant::now();
    run(
        Command::new("xvfb-run")
            .args([
                "-a",
                "-s",
                "-screen 0 1280x720x24",
                "blender",
                "--factory-startup",
            ])
            .args(["--addons", "painterly_render", "--python-exit-code", "1"])
            .arg(&start)
            .arg("--python")
            .arg(root.join("tests/blender/viewport.py"))
            .arg("--")
            .arg(&dir)
            .env("BLENDER_USER_SCRIPTS", &s.scripts)
            .env("PAINTERLY_VIEWPORT_LOG", &dir)
            .current_dir(&dir),
        "the viewport under xvfb-run",
    );
    println!(
        "Blender's GUI under xvfb-run: {:.1} s",
        t.elapsed().as_secs_f64()
    );
    let views: Vec<serde_json::Value> = std::fs::read_to_string(dir.join("views.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let painted = |n: usize| -> image::RgbaImage {
        let v = &views[n - 1];
        let (w, h) = (v["width"].as_u64().unwrap(), v["height"].as_u64().unwrap());
        let scale = v["scale"].as_f64().unwrap();
        let (w, h) = ((w as f64 * scale) as u32, (h as f64 * scale) as u32);
        let bytes = std::fs::read(dir.join(format!("view-{n}.rgba"))).unwrap();
        image::RgbaImage::from_raw(w, h, bytes).unwrap()
    };
    // The capture against the frame painted, off the area's corner widgets.
    let differs = |shot: &image::RgbaImage, frame: &image::RgbaImage| -> f64 {
        assert_eq!(shot.dimensions(), frame.dimensions());
        let (w, h) = shot.dimensions();
        let (mut sum, mut n) = (0u64, 0u64);
        for y in 16..h - 16 {
            for x in 16..w - 16 {
                let (a, b) = (shot.get_pixel(x, y), frame.get_pixel(x, y));
                sum += (0..3).map(|c| a[c].abs_diff(b[c]) as u64).sum::<u64>();
                n += 3;
            }
        }
        sum as f64 / n as f64
    };
    let shot = |n: usize| {
        image::open(dir.join(format!("shot-{n}.png")))
            .unwrap()
            .to_rgba8()
    };
    let first = differs(&shot(1), &painted(1));
    let last = views.len();
    let full = |n: usize| views[n - 1]["scale"].as_f64() == Some(1.0);
    assert!(last >= 2 && full(last), "{views:?}");
    let second = differs(&shot(2), &painted(last));
    let (before, after) = (painted(1), painted(last));
    let changed = before
        .pixels()
        .zip(after.pixels())
        .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 8))
        .count();
    let ms = |n: usize| 1e3 * views[n - 1]["seconds"].as_f64().unwrap();
    println!(
        "viewport {}x{}: the capture differs from painterly's frame by {first:.2} levels (mean), \
         {second:.2} after the brush size changed ({} frames painted, the last {:.0} ms; the \
         first {:.0} ms, pipelines built); {changed} pixels of the frames before and after differ",
        views[0]["width"],
        views[0]["height"],
        last,
        ms(last),
        ms(1)
    );
    assert!(first < 1.5 && second < 1.5, "{first} {second}");
    assert!(
        changed > 1000,
        "the panel change did not repaint: {changed}"
    );
}

#[test]
fn blenders_cryptomatte_node_picks_an_object_from_a_painterly_render() {
    let Some(s) = setup() else { return };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = s.blender(
        &[FACTORY, &["--python"]].concat(),
        &[
            root.join("tests/blender/cryptomatte.py").to_str().unwrap(),
            "--",
            s.dir.to_str().unwrap(),
        ],
        "cryptomatte.py",
    );
    let log = String::from_utf8_lossy(&out.stdout);
    let line = log
        .lines()
        .find(|l| l.contains("painterly cryptomatte test"));
    println!("{}", line.unwrap_or("(no layer line)"));
    let passes = s.exr("crypto.exr");
    for name in ["CryptoObject00.R", "CryptoObject02.A", "CryptoMaterial01.G"] {
        assert_eq!(passes.pass(name).len(), 240 * 160, "{name}");
    }
    let index = passes.pass("IndexOB.X");
    let matte = s.exr("matte0001.exr");
    let m = matte.get("R");
    // The node's matte of Left against the object index: over half on Left's pixels, under
    // half elsewhere, on 99 % of them; none on Right's inside; soft at Left's edge.
    let n = index.len();
    let agree = (0..n)
        .filter(|&p| (m[p] > 0.5) == (index[p] == 1.0))
        .count();
    let on_right = (0..n).filter(|&p| index[p] == 2.0 && m[p] > 0.01).count();
    let right = index.iter().filter(|&&i| i == 2.0).count();
    let soft = m.iter().filter(|&&c| c > 0.02 && c < 0.98).count();
    let left = index.iter().filter(|&&i| i == 1.0).count();
    println!(
        "Blender's Cryptomatte node, Left: agrees with IndexOB on {:.2} % of {n} pixels ({left} \
         Left's), {on_right} of Right's {right} touched, {soft} soft pixels",
        100.0 * agree as f64 / n as f64
    );
    assert!(left > 2000 && right > 2000, "{left} {right}");
    assert!(agree as f64 >= 0.99 * n as f64, "{agree} of {n}");
    assert!(on_right <= right / 100, "{on_right} of {right}");
    assert!(soft >= 30, "{soft}");
}

/// Blender's Vector pass from a PAINTERLY render is Cycles' own: a sphere moving and turning,
/// a cube twisted more each frame (a deforming mesh) and a panning camera, rendered at frame 2
/// by both engines (tests/blender/vector.py). Inside each object (pixels whose 3x3
/// neighbourhood is that object in both renders' IndexOB), each of the four components
/// (towards the previous frame and from the next, in pixels, y up) agrees with Cycles'
/// within 0.1 px at the median and 0.5 px at the 99th percentile.
#[test]
fn the_vector_pass_is_cycles_motion() {
    let Some(s) = setup() else { return };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    s.blender(
        &[FACTORY, &["--python"]].concat(),
        &[
            root.join("tests/blender/vector.py").to_str().unwrap(),
            "--",
            s.dir.to_str().unwrap(),
        ],
        "vector.py",
    );
    let cycles = s.exr("vector-cycles_0002.exr");
    let ours = s.exr("vector-painterly_0002.exr");
    let w = cycles.width;
    let inside = |ids: &[f32], i: usize, k: f32| {
        let (x, y) = ((i % w) as i64, (i / w) as i64);
        (-1..=1).all(|dy| {
            (-1..=1).all(|dx| {
                let (u, v) = (x + dx, y + dy);
                u >= 0 && v >= 0 && (u as usize) < w && {
                    let j = v as usize * w + u as usize;
                    j < ids.len() && ids[j] == k
                }
            })
        })
    };
    let (ic, ip) = (cycles.pass("IndexOB.X"), ours.pass("IndexOB.X"));
    for (k, name) in [(1.0, "sphere"), (2.0, "twisted cube")] {
        let pixels: Vec<usize> = (0..ic.len())
            .filter(|&i| inside(ic, i, k) && inside(ip, i, k))
            .collect();
        assert!(pixels.len() > 5_000, "{name}: {} pixels", pixels.len());
        for c in ["X", "Y", "Z", "W"] {
            let (a, b) = (
                cycles.pass(&format!("Vector.{c}")),
                ours.pass(&format!("Vector.{c}")),
            );
            let mut d: Vec<f32> = pixels.iter().map(|&i| (a[i] - b[i]).abs()).collect();
            d.sort_by(f32::total_cmp);
            let q = |f: f64| d[((d.len() - 1) as f64 * f) as usize];
            let size = pixels.iter().map(|&i| a[i].abs()).sum::<f32>() / pixels.len() as f32;
            println!(
                "{name}, Vector.{c}: Cycles' mean |{c}| {size:.3} px; painterly against it \
                 {:.4} px (median), {:.4} px (99th percentile) over {} px",
                q(0.5),
                q(0.99),
                pixels.len()
            );
            assert!(q(0.5) < 0.1 && q(0.99) < 0.5, "{name} Vector.{c}");
        }
        let x = cycles.pass("Vector.X");
        let moving = pixels.iter().map(|&i| x[i].abs()).sum::<f32>() / pixels.len() as f32;
        assert!(moving > 2.0, "{name} hardly moves: {moving} px");
    }
}

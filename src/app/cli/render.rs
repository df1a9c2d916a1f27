//! `painterly render`: one picture to a PNG file (or, with `--explain`, what its frame builds).

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use super::args::SceneArgs;
use crate::aov::AovLayer;
use crate::app::output::{StrokeFormat, output_dir, write_atomic, write_png};
use crate::export::StrokeExport;
use crate::gpu::Gpu;
use crate::render::Readback;
use crate::render::Renderer;
use crate::render::plan::Plan;
use crate::settings::effects::DirectionSource;
#[derive(Args, Debug)]
pub(super) struct RenderArgs {
    #[command(flatten)]
    pub(super) scene: SceneArgs,
    /// Print what the frame builds (passes, attachments and formats, buffers and sizes, shader
    /// variants, bytes written per frame) and exit without rendering.
    #[arg(long)]
    explain: bool,
    /// Output PNG file.
    #[arg(long, short, default_value = "painterly.png")]
    out: PathBuf,
    /// Also export every drawn stroke in paint order: FILE.json (id, object, layer, centre,
    /// angle, size, colour, opacity, depth, a curve's points; docs/STROKES.md) or FILE.svg (each
    /// stroke as a vector shape, for vector programs and plotters).
    #[arg(long, value_name = "FILE")]
    strokes: Option<PathBuf>,
    /// Also write the frame's layers for a compositor as one multichannel OpenEXR file:
    /// R G B A (the painted frame, linear), base.R/G/B (the Gooch shading), Z (view-space
    /// depth, background +inf), N.X/Y/Z (view-space normal), direction.X/Y, object.id,
    /// stroke.id (the top stroke's id + 1), coverage. A scene file's `[output] aov` sets it too.
    #[arg(long, value_name = "FILE.exr")]
    aov: Option<PathBuf>,
    /// The layers --aov writes, comma-separated: color, base, depth, normal, direction,
    /// object, stroke, style, coverage [all of these], and cryptomatte (CryptoObject and
    /// CryptoMaterial, Psyop's specification: a pass at 16 samples a pixel, only by name).
    /// Normal, stroke and cryptomatte each cost a target (stroke and cryptomatte a pass) that
    /// a frame without them never builds.
    #[arg(long, value_name = "LIST", requires = "aov", value_parser = parse_aov_layer, value_delimiter = ',')]
    aov_layers: Option<Vec<AovLayer>>,
    /// Also write the painting's layers as an OpenRaster file, which Krita, GIMP and MyPaint
    /// open: background, underpainting and strokes (over transparency; a layer per
    /// coarse-to-fine layer with --layers), composited normally the PNG's picture. Compute
    /// pipeline, without impasto; the strokes are painted a second time for it.
    #[arg(long, value_name = "FILE.ora")]
    ora: Option<PathBuf>,
}

/// One AOV layer by name (clap splits the list on commas).
pub(super) fn parse_aov_layer(s: &str) -> Result<AovLayer, String> {
    match AovLayer::parse_list(s)
        .map_err(|e| e.to_string())?
        .as_slice()
    {
        [layer] => Ok(*layer),
        _ => Err("give one layer name between commas".into()),
    }
}

pub(super) fn run(args: &RenderArgs) -> Result<()> {
    let spec = args.scene.spec()?;
    let settings = &spec.settings;
    let strokes = match &args.strokes {
        Some(path) if !args.explain => {
            output_dir(path)?;
            Some((path, StrokeFormat::of(path)?))
        }
        _ => None,
    };
    // The flags over the scene file's [output] table.
    // Every layer by default but the sequence's motion, which needs a previous frame.
    let aov = args.aov.clone().or(spec.output.aov.clone()).map(|path| {
        let layers = (args.aov_layers.clone())
            .or(spec.output.aov_layers.clone())
            .unwrap_or_else(|| AovLayer::FRAME.to_vec());
        (path, layers)
    });
    if aov
        .as_ref()
        .is_some_and(|(_, l)| l.contains(&AovLayer::Motion))
    {
        anyhow::bail!(
            "the motion layer compares a frame with the sequence's previous one: write it with \
             painterly animate --aov --aov-layers motion (render's --aov writes the others)"
        );
    }
    if let Some(path) = &args.ora {
        crate::ora::check(settings).with_context(|| format!("--ora {}", path.display()))?;
    }
    if !args.explain {
        output_dir(&args.out)?;
        if let Some((path, _)) = &aov {
            output_dir(path)?;
        }
        if let Some(path) = &args.ora {
            output_dir(path)?;
        }
    }
    let (scene, name) = spec.build()?;
    describe_model(&scene, &name, settings);
    let renderer = Renderer::from_gpu(Gpu::new()?)
        .with_seed_cache(crate::scene::mesh::seed_cache::SeedCache::user());
    println!("adapter: {}", renderer.gpu.describe());
    if args.explain {
        let layout = renderer.plan_layout(settings)?;
        let styles: Vec<_> = std::iter::once(scene.style.as_ref())
            .chain(scene.others.iter().map(|o| o.style.as_ref()))
            .collect();
        let painted = std::iter::once(&scene.mesh)
            .chain(scene.others.iter().map(|o| &o.mesh))
            .any(|m| m.maps.is_some());
        print!(
            "{}",
            Plan::styled(settings, &layout, &scene.mesh, &styles, painted)
        );
        let lines = scene.style_lines();
        if !lines.is_empty() {
            println!("styles (over the scene's; a material's, then its object's):");
            for l in lines {
                println!("  {l}");
            }
        }
        return Ok(());
    }
    if strokes.is_some() && settings.pipeline == crate::settings::Pipeline::Vertex {
        anyhow::bail!(
            "--strokes exports the compute pipeline's strokes; the vertex pipeline draws a grid \
             of quads it never stores (drop --pipeline vertex)"
        );
    }
    let aov_readback = aov.as_ref().map(|(_, l)| AovLayer::readback(l));
    let readback = Readback {
        image: true,
        // The object ids name each stroke's object (screen anchor, several objects).
        gbuffer: aov.is_some()
            || args.ora.is_some()
            || (strokes.is_some() && !scene.others.is_empty()),
        strokes: strokes.is_some() || aov_readback.is_some_and(|r| r.strokes),
        normals: aov_readback.is_some_and(|r| r.normals),
        stroke_ids: aov_readback.is_some_and(|r| r.stroke_ids),
        cryptomatte: aov_readback.map_or(0, |r| r.cryptomatte),
        stroke_layer: args.ora.is_some(),
    };
    let frame = renderer.render(&scene, settings, readback)?;
    let l = &frame.layout;
    let candidates = if frame.surface.is_empty() {
        format!(
            "{} candidates ({}x{} cells of {} px)",
            l.candidates, l.grid_w, l.grid_h, l.cell
        )
    } else {
        // Each object's (and each layer's) dispatch: the seeds its clusters' bounds keep.
        let run: u32 = frame.surface.iter().map(|p| p.seed_count).sum();
        format!(
            "{run} candidates (the surface seeds run of {} a mesh, the rest culled by cluster)",
            settings.seeds
        )
    };
    println!(
        "strokes: {candidates}, {} drawn{}",
        frame.args.instance_count,
        if frame.args.kept > frame.args.instance_count {
            format!(" ({} survived; capacity {})", frame.args.kept, l.capacity)
        } else {
            String::new()
        }
    );
    println!("time: {}", frame.timings);
    write_png(&frame.image, &args.out)?;
    println!(
        "wrote {} ({}x{})",
        args.out.display(),
        settings.width,
        settings.height
    );
    if let Some((path, layers)) = &aov {
        let mut names = Vec::new();
        write_atomic(path, |tmp| {
            names = crate::aov::write_exr(&frame, layers, tmp)?;
            Ok(())
        })?;
        println!("wrote {} (channels {})", path.display(), names.join(" "));
    }
    if let Some(path) = &args.ora {
        let (names, diff) = crate::ora::write_frame(&frame, settings, &scene.object_names(), path)?;
        println!(
            "wrote {} (layers {}; composited, the PNG within {diff:.2} levels on average)",
            path.display(),
            names.join(", ")
        );
    }
    if let Some((path, format)) = strokes {
        let export = StrokeExport::of_frame(&frame, settings.background)?;
        format.write(&export, path)?;
        println!("wrote {} ({} strokes)", path.display(), export.count);
    }
    Ok(())
}

/// Prints what the model is (its size, where its stroke directions come from, its light) and
/// warns where the settings ask for directions it lacks.
fn describe_model(scene: &crate::Scene, name: &str, settings: &crate::RenderSettings) {
    let m = &scene.mesh;
    println!(
        "model: {name}: {} vertices, {} triangles; directions from UVs {}, from surface {} (mean confidence {:.2}){}",
        m.vertices.len(),
        m.indices.len() / 3,
        m.directions.from_uv,
        m.directions.from_surface,
        m.directions.mean_confidence,
        if m.computed_normals {
            "; normals computed"
        } else {
            ""
        }
    );
    if let Some(l) = &scene.light {
        let t = l.towards;
        println!(
            "light: the file's light '{}', towards ({:.2}, {:.2}, {:.2}) in world space \
             (--light overrides it, --file-light none ignores it)",
            l.name, t.x, t.y, t.z
        );
    }
    if settings.effects.tangent_align
        && settings.effects.direction == DirectionSource::Uv
        && m.directions.from_uv == 0
    {
        log::warn!(
            "direction = uv, but {name} has no UV tangents: every stroke takes the fallback angle"
        );
    }
}

//! Pictures fit for a paper: the size asked (`--width`, `--height`, and
//! the library's `PictureSize`), µ and ± in the labels, the colour bar
//! labelled at both ends, the legend of shaded bands and the named tails.

use crate::common::{rejected, tempdir, twotail};

use nalgebra::Vector2;
use std::path::Path;
use twotail::plot::PictureSize;
use twotail::plot::{Chart, PictureFile, Series, SeriesStyle, swim_strobe, xy_chart};
use twotail::sweep::{ReversalRow, Sweep, SweepPoint};

use crate::common::velocity_map;

/// A sweep of 6 ratios x 30 frequencies whose velocity changes sign at
/// `f = 10 / ratio` Hz, with `max |U| = u_max_um_s` at its first point.
fn sweep(u_max_um_s: f64) -> (Sweep, Vec<ReversalRow>) {
    let ratios: Vec<f64> = (0..6).map(|i| 1.0 + 0.2 * i as f64).collect();
    let frequencies: Vec<f64> = (0..30).map(|j| 1.0 + j as f64 * 19.0 / 29.0).collect();
    let mut points = Vec::new();
    for &r in &ratios {
        for &f in &frequencies {
            // |U| <= 0.5 um/s everywhere but at the first point.
            let u = 0.05e-6 * (10.0 / r - f).clamp(-10.0, 10.0);
            points.push(SweepPoint {
                ratio: r,
                frequency: f,
                velocity: if points.is_empty() {
                    u_max_um_s * 1e-6
                } else {
                    u
                },
                head_angle_amplitude: 0.1,
                head_lateral_amplitude: 1e-6,
                thrust_short: 1e-12,
                thrust_long: -1e-12,
                thrust_head: 0.0,
                sperm_short: 1.0,
                sperm_long: 2.0,
                balance_residual: 1e-14,
                velocity_scale: 1e-5,
                periodic_error: 0.0,
            });
        }
    }
    let reversals = ratios
        .iter()
        .map(|&r| ReversalRow {
            ratio: r,
            roots: vec![10.0 / r],
            balanced: false,
        })
        .collect();
    let sweep = Sweep {
        ratios,
        frequencies,
        points,
    };
    (sweep, reversals)
}

/// The `width` and `height` attributes of an SVG document's root.
fn svg_size(path: &Path) -> (u32, u32) {
    let text = std::fs::read_to_string(path).unwrap();
    let root = &text[text.find("<svg").unwrap()..];
    let root = &root[..root.find('>').unwrap()];
    let attr = |name: &str| -> u32 {
        let at = root.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        root[at..].split('"').next().unwrap().parse().unwrap()
    };
    (attr("width"), attr("height"))
}

/// The width and height of a PNG file, from its IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{path:?} is no PNG"
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The texts of an SVG document's `<text>` elements.
fn svg_texts(path: &Path) -> Vec<String> {
    placed_texts(path).into_iter().map(|(_, t)| t).collect()
}

/// The texts of an SVG document's `<text>` elements with their `x`.
fn placed_texts(path: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    text.split("<text")
        .skip(1)
        .map(|t| {
            let x = t.split("x=\"").nth(1).unwrap().split('"').next().unwrap();
            let body = &t[t.find('>').unwrap() + 1..];
            (
                x.parse().unwrap(),
                body[..body.find("</text>").unwrap()].trim().to_string(),
            )
        })
        .collect()
}

/// The labels of the velocity map's colour bar (right of x = 790 px).
fn colour_bar_labels(path: &Path) -> Vec<String> {
    let texts = placed_texts(path).into_iter();
    texts.filter(|(x, _)| *x > 790.0).map(|(_, t)| t).collect()
}

// ------------------------------------------------------------ sizes

#[test]
fn the_svg_and_the_png_have_the_size_asked() {
    let dir = tempdir();
    let (s, r) = sweep(1.8);
    let svg = dir.path().join("map.svg");
    velocity_map(&svg, &s, &r).unwrap();
    assert_eq!(svg_size(&svg), (900, 650), "the picture's own size");
    let size = PictureSize::new(1234, 667);
    velocity_map((svg.as_path(), size), &s, &r).unwrap();
    assert_eq!(svg_size(&svg), (1234, 667));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("viewBox=\"0 0 1234 667\""), "user units = px");
    let png = dir.path().join("map.png");
    velocity_map(PictureFile::new(&png, size), &s, &r).unwrap();
    assert_eq!(png_size(&png), (2468, 1334), "twice the layout by default");
    let file = PictureFile::new(&png, size.scaled(1));
    velocity_map(file, &s, &r).unwrap();
    assert_eq!(png_size(&png), (1234, 667));
}

#[test]
fn one_side_given_keeps_the_pictures_proportions() {
    let wide = PictureSize {
        width_px: Some(1800),
        height_px: None,
        scale: None,
    };
    assert_eq!(wide.resolve((900, 650)), (1800, 1300));
    let tall = PictureSize {
        width_px: None,
        height_px: Some(600),
        scale: None,
    };
    assert_eq!(tall.resolve((1200, 600)), (1200, 600));
    assert_eq!(tall.resolve((900, 780)), (692, 600));
    // The side that follows stays in range.
    let narrow = PictureSize {
        width_px: Some(600),
        height_px: None,
        scale: None,
    };
    assert_eq!(narrow.resolve((1200, 300)), (600, 600));
    assert_eq!(PictureSize::default().resolve((800, 600)), (800, 600));
}

#[test]
fn a_size_out_of_range_is_refused_and_nothing_is_written() {
    let dir = tempdir();
    let (s, r) = sweep(1.8);
    let svg = dir.path().join("map.svg");
    for (w, h) in [(399, 500), (500, 10001), (0, 0)] {
        let err = velocity_map((svg.as_path(), PictureSize::new(w, h)), &s, &r).unwrap_err();
        let text = err.to_string();
        assert!(text.contains("[600, 10000]"), "{text}");
        assert!(
            text.contains("width_px") || text.contains("height_px"),
            "{text}"
        );
        assert!(!svg.exists(), "{w} x {h} wrote a picture");
    }
    // Large and small pictures in range render.
    for (w, h) in [(600, 600), (3000, 2000)] {
        let png = dir.path().join(format!("map_{w}.png"));
        velocity_map((png.as_path(), PictureSize::new(w, h)), &s, &r).unwrap();
        assert_eq!(png_size(&png), (2 * w, 2 * h));
    }
}

// ------------------------------------------------------------ glyphs

#[test]
fn the_velocity_map_says_micrometres_and_labels_both_ends_of_its_colour_bar() {
    let dir = tempdir();
    let (s, r) = sweep(1.8);
    let svg = dir.path().join("map.svg");
    velocity_map(&svg, &s, &r).unwrap();
    let texts = svg_texts(&svg);
    assert!(
        texts.iter().any(|t| t.contains("velocity (µm/s)")),
        "{texts:?}"
    );
    assert!(!texts.iter().any(|t| t.contains("um/s")), "{texts:?}");
    let texts = colour_bar_labels(&svg);
    for end in ["1.8", "-1.8"] {
        assert!(
            texts.iter().any(|t| t == end),
            "no colour bar label {end}: {texts:?}"
        );
    }
}

#[test]
fn the_colour_bar_ends_are_labelled_with_three_digits_and_crowd_out_close_ticks() {
    let dir = tempdir();
    let svg = dir.path().join("map.svg");
    // 5.2: the round tick 5 would touch the end label; it is left out.
    let (s, r) = sweep(5.2345);
    velocity_map(&svg, &s, &r).unwrap();
    let texts = colour_bar_labels(&svg);
    for label in ["5.23", "-5.23", "2", "-2", "0"] {
        assert!(
            texts.iter().any(|t| t == label),
            "no label {label}: {texts:?}"
        );
    }
    for crowded in ["5", "-5"] {
        assert!(
            !texts.iter().any(|t| t == crowded),
            "{crowded} beside the end: {texts:?}"
        );
    }
}

/// A straight robot of two tails of 10 nodes, `short` and `long` um, on
/// either side of its head, at two instants, and its path.
#[allow(clippy::type_complexity)]
fn two_tails(
    short: f64,
    long: f64,
) -> (
    Vec<(f64, Vec<Vec<Vector2<f64>>>)>,
    Vec<(f64, Vector2<f64>, f64)>,
    Vec<(f64, Vector2<f64>)>,
) {
    let tail = |from: f64, length: f64| -> Vec<Vector2<f64>> {
        (0..10)
            .map(|i| Vector2::new(from + length * 1e-6 * i as f64 / 9.0, 2e-6 * i as f64))
            .collect()
    };
    let shapes = (0..2)
        .map(|k| (k as f64, vec![tail(-40e-6, -short), tail(40e-6, long)]))
        .collect();
    let head = (0..2).map(|k| (k as f64, Vector2::zeros(), 0.0)).collect();
    let path = (0..5)
        .map(|k| (k as f64, Vector2::new(0.0, 1e-6 * k as f64)))
        .collect();
    (shapes, head, path)
}

#[test]
fn the_strobe_names_the_long_and_the_short_tail() {
    let dir = tempdir();
    let svg = dir.path().join("strobe.svg");
    let (shapes, head, path) = two_tails(150.0, 300.0);
    swim_strobe(&svg, &shapes, &head, (40e-6, 15e-6), &path, "t").unwrap();
    let texts = svg_texts(&svg);
    for label in ["long tail", "short tail", "x (µm)", "y (µm)"] {
        assert!(texts.iter().any(|t| t == label), "no {label}: {texts:?}");
    }
    assert!(!texts.iter().any(|t| t.contains("(um)")), "{texts:?}");
    // Tails of one length are each just a tail.
    let (shapes, head, path) = two_tails(200.0, 200.0);
    swim_strobe(&svg, &shapes, &head, (40e-6, 15e-6), &path, "t").unwrap();
    let texts = svg_texts(&svg);
    assert_eq!(
        texts.iter().filter(|t| *t == "tail").count(),
        2,
        "{texts:?}"
    );
    assert!(!texts.iter().any(|t| t.contains("long tail")), "{texts:?}");
}

#[test]
fn labelled_bands_are_in_the_legend() {
    let dir = tempdir();
    let svg = dir.path().join("chart.svg");
    let chart = Chart {
        series: vec![Series {
            label: "speed".into(),
            points: vec![(1.0, 1.0), (20.0, -1.0)],
            x_err: vec![],
            y_err: vec![],
            style: SeriesStyle::Line,
            colour: (200, 30, 30),
        }],
        bands: vec![(2.0, 5.0, (200, 30, 30)), (6.0, 8.0, (30, 110, 200))],
        band_labels: vec!["window A".into(), String::new()],
        ..Chart::default()
    };
    xy_chart(&svg, &chart).unwrap();
    let texts = svg_texts(&svg);
    assert!(texts.iter().any(|t| t == "window A"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "speed"), "{texts:?}");
}

// ------------------------------------------------------------ PNG

/// A chart of one pure red diagonal line, unlabelled.
fn diagonal() -> Chart {
    Chart {
        series: vec![Series {
            label: String::new(),
            points: (0..50)
                .map(|i| (f64::from(i), f64::from(i) * 0.7))
                .collect(),
            x_err: vec![],
            y_err: vec![],
            style: SeriesStyle::Line,
            colour: (255, 0, 0),
        }],
        ..Chart::default()
    }
}

/// Regression: the PNG's lines were not anti-aliased (stepped curves in
/// the strobe). The edge of a red line on white blends, (255, g, g) with
/// g between the two; text is grey and never has that colour.
#[test]
fn png_lines_are_anti_aliased() {
    let dir = tempdir();
    let png = dir.path().join("line.png");
    xy_chart(
        PictureFile::new(&png, PictureSize::default().scaled(1)),
        &diagonal(),
    )
    .unwrap();
    let pixmap = resvg::tiny_skia::Pixmap::decode_png(&std::fs::read(&png).unwrap()).unwrap();
    let blended = pixmap
        .pixels()
        .iter()
        .filter(|p| p.red() == 255 && p.green() == p.blue() && (40..=215).contains(&p.green()))
        .count();
    assert!(
        blended > 100,
        "{blended} blended pixels on the line's edges"
    );
}

#[test]
fn the_same_picture_gives_the_same_png_bytes() {
    let dir = tempdir();
    let (s, r) = sweep(1.8);
    let bytes = |name: &str| {
        let png = dir.path().join(name);
        velocity_map(&png, &s, &r).unwrap();
        std::fs::read(png).unwrap()
    };
    assert_eq!(bytes("a.png"), bytes("b.png"));
}

#[test]
fn a_png_is_the_layout_times_the_scale_and_an_svg_is_the_same_at_every_scale() {
    let dir = tempdir();
    let d = dir.path();
    let small = ["sweep", "--ratio", "1.2,1.6", "--freq", "1:20:20"];
    let run = |args: &[&str]| {
        twotail(d)
            .args([&small[..], args].concat())
            .assert()
            .success();
    };
    run(&[
        "--out", "a.csv", "--plot", "a.png", "--width", "600", "--height", "600", "--scale", "3",
    ]);
    assert_eq!(png_size(&d.join("a.png")), (1800, 1800));
    run(&[
        "--out", "b.csv", "--plot", "b.png", "--width", "600", "--height", "600", "--scale", "1",
    ]);
    assert_eq!(png_size(&d.join("b.png")), (600, 600));
    run(&["--out", "c.csv", "--plot", "c.png", "--width", "1200"]);
    assert_eq!(
        png_size(&d.join("c.png")),
        (2400, 1734),
        "scale 2 by default"
    );
    run(&["--out", "d.csv", "--plot", "d.svg", "--scale", "4"]);
    run(&["--out", "e.csv", "--plot", "e.svg"]);
    let svg = |name: &str| std::fs::read(d.join(name)).unwrap();
    assert_eq!(svg("d.svg"), svg("e.svg"));
}

#[test]
fn a_scale_out_of_range_exits_2_naming_it_and_writes_nothing() {
    let small = [
        "sweep", "--ratio", "1.2,1.6", "--freq", "1:20:20", "--out", "s.csv", "--plot", "s.png",
    ];
    for bad in ["0", "9"] {
        let args = [&small[..], &["--scale", bad]].concat();
        rejected(&args, &[], &["--scale", bad, "[1, 8]"]);
    }
    rejected(
        &["field-map", "--out", "f.png", "--scale", "12"],
        &[],
        &["--scale", "12", "[1, 8]"],
    );
    rejected(
        &[
            "design", "steer", "--out", "steer", "--format", "png", "--scale", "0",
        ],
        &[],
        &["--scale", "0", "[1, 8]"],
    );
}

/// Regression: the uncertainty histogram drew the measurement as a bare
/// line, and its legend covered the 20 Hz line.
#[test]
fn a_histogram_draws_a_spread_with_its_band_and_its_legend_below_the_plot() {
    let dir = tempdir();
    let svg = dir.path().join("h.svg");
    let h = twotail::plot::Histogram {
        bins: 10,
        markers: vec![(20.0, "top, 20 Hz".into(), (128, 128, 128))],
        spreads: vec![twotail::plot::Spread {
            value: 5.4,
            sd: 0.7,
            label: "measured 5.4 ± 0.7 Hz".into(),
            colour: (0, 0, 0),
        }],
        ..Default::default()
    };
    let values: Vec<f64> = (0..100).map(|i| 2.0 + f64::from(i % 17) * 0.1).collect();
    h.write(&svg, &values).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    // The band: a translucent black rectangle over the plot's height.
    let band = text.split("<rect").skip(1).any(|r| {
        let tall = r
            .split("height=\"")
            .nth(1)
            .and_then(|h| h.split('"').next());
        let tall = tall
            .and_then(|h| h.parse::<f64>().ok())
            .is_some_and(|h| h > 100.0);
        tall && r.contains("opacity=\"0.2\" fill=\"#000000\"")
    });
    assert!(band, "no band");
    // The legend's labels sit below the plot's x axis label.
    let y_of = |needle: &str| {
        let chunk = text.split("<text").find(|t| t.contains(needle)).unwrap();
        let y = chunk
            .split("y=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        y.parse::<f64>().unwrap()
    };
    let axis = y_of("count");
    for label in ["top, 20 Hz", "measured 5.4 ± 0.7 Hz", "100 values"] {
        assert!(y_of(label) > 480.0 && y_of(label) > axis, "{label}");
    }
}

// ------------------------------------------------------------ the CLI

#[test]
fn every_command_that_draws_takes_width_and_height() {
    let dir = tempdir();
    let d = dir.path();
    let run = |args: &[&str]| {
        twotail(d).args(args).assert().success();
    };
    let small = ["sweep", "--ratio", "1.2,1.6", "--freq", "1:20:20"];
    run(&[
        &small[..],
        &["--out", "s.csv", "--width", "1000", "--height", "600"],
    ]
    .concat());
    assert_eq!(svg_size(&d.join("s.svg")), (1000, 600));
    run(&[
        "field-map",
        "--resolution",
        "21",
        "--out",
        "f.png",
        "--period-plot",
        "p.svg",
        "--width",
        "640",
    ]);
    assert_eq!(png_size(&d.join("f.png")), (1280, 1200));
    assert_eq!(svg_size(&d.join("p.svg")), (640, 600));
    run(&[
        "simulate",
        "--freq",
        "5",
        "--plot",
        "strobe.svg",
        "--height",
        "600",
    ]);
    assert_eq!(svg_size(&d.join("strobe.svg")), (1200, 600));
    let texts = svg_texts(&d.join("strobe.svg"));
    assert!(texts.iter().any(|t| t == "long tail"), "{texts:?}");
    run(&[
        "design", "steer", "--out", "steer", "--format", "png", "--width", "1100", "--height",
        "700",
    ]);
    assert_eq!(png_size(&d.join("steer/design_steering.png")), (2200, 1400));
    run(&[
        "design",
        "steer",
        "--out",
        "steer_svg",
        "--width",
        "1000",
        "--height",
        "650",
    ]);
    let texts = svg_texts(&d.join("steer_svg/design_steering.svg"));
    for words in [
        "window A",
        "robot 1 forward, robot 2 back",
        "robot 1 back, robot 2 forward",
    ] {
        assert!(
            texts.iter().any(|t| t.contains(words)),
            "no {words}: {texts:?}"
        );
    }
    run(&[
        "design",
        "reversal",
        "--target-hz",
        "5",
        "--out",
        "rev",
        "--width",
        "700",
        "--height",
        "600",
    ]);
    assert_eq!(svg_size(&d.join("rev/design_reversal.svg")), (700, 600));
    run(&[
        "compare", "--models", "steady", "--out", "cmp", "--width", "800", "--height", "800",
    ]);
    assert_eq!(svg_size(&d.join("cmp/compare_reversals.svg")), (800, 800));
    assert_eq!(svg_size(&d.join("cmp/compare_speeds.svg")), (800, 800));
}

#[test]
fn uncertainty_histograms_take_the_size_and_say_plus_minus() {
    let dir = tempdir();
    let args = [
        "uncertainty",
        "--samples",
        "20",
        "--out",
        "mc",
        "--width",
        "1000",
        "--height",
        "600",
    ];
    twotail(dir.path()).args(args).assert().success();
    let mc = dir.path().join("mc");
    let pictures: Vec<_> = std::fs::read_dir(&mc)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    assert!(!pictures.is_empty());
    for p in &pictures {
        assert_eq!(svg_size(p), (1000, 600), "{p:?}");
    }
    let texts: Vec<String> = pictures.iter().flat_map(|p| svg_texts(p)).collect();
    assert!(texts.iter().any(|t| t.contains(" ± ")), "{texts:?}");
    assert!(!texts.iter().any(|t| t.contains("+-")), "{texts:?}");
    // Regression: "sd 0.421" without its unit, and "0 none in band".
    let sds: Vec<&String> = texts.iter().filter(|t| t.contains(" sd ")).collect();
    assert!(!sds.is_empty(), "{texts:?}");
    for t in sds {
        assert!(t.ends_with(" Hz") || t.ends_with(" µm/s"), "{t}");
    }
    assert!(!texts.iter().any(|t| t.starts_with("0 ")), "{texts:?}");
    // The data stay ASCII.
    let summary = std::fs::read_to_string(mc.join("summary.csv")).unwrap();
    assert!(summary.is_ascii());
}

#[test]
fn a_bad_width_or_height_exits_2_naming_the_flag_and_writes_nothing() {
    let small = [
        "sweep", "--ratio", "1.2,1.6", "--freq", "1:20:20", "--out", "s.csv",
    ];
    rejected(
        &[&small[..], &["--width", "50"]].concat(),
        &[],
        &["--width", "50", "[600, 10000]"],
    );
    rejected(
        &["field-map", "--out", "f.png", "--height", "20000"],
        &[],
        &["--height", "20000", "[600, 10000]"],
    );
    rejected(
        &["design", "steer", "--out", "steer", "--width", "399"],
        &[],
        &["--width", "399"],
    );
    rejected(
        &[
            "simulate", "--freq", "5", "--plot", "s.svg", "--height", "0",
        ],
        &[],
        &["--height", "0"],
    );
    rejected(
        &["uncertainty", "--out", "mc", "--width=-3"],
        &[],
        &["--width", "-3"],
    );
}

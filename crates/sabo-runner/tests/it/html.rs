//! `results.html`: the page of Example 1 parses, names nothing outside
//! itself and shows summary.json's numbers; `sabo report` rebuilds it byte
//! for byte; its size (Example 1, a 2,000-particle run); an ensemble's page
//! links its members' pages; and, where a browser is found, a real
//! headless Chromium draws the playback and shows the final state with
//! scripts off.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use common::{os, sabo};
use serde_json::Value;

/// Example 1 (the built-in scenario) run once for this module's tests;
/// its results folder.
fn example1() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = common::workdir("html", "example1");
        let out = sabo(&[os("run"), os("--out"), os("ex1"), os("--no-progress")], &dir);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        dir.join("ex1")
    })
}

/// The page's text, parsed as XML (the page is written in XHTML syntax:
/// stricter than HTML, so a page that parses so parses as HTML).
fn parse(text: &str) -> roxmltree::Document<'_> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    roxmltree::Document::parse_with_options(text, options).unwrap_or_else(|e| panic!("not well-formed: {e}"))
}

/// The value at the dotted `path` of `json` (object keys, array indices).
fn at<'a>(json: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(json, |v, k| match v {
        Value::Array(a) => a.get(k.parse::<usize>().ok()?),
        _ => v.get(k),
    })
}

/// Asserts that the page names nothing outside itself: no address, no
/// `src` but `data:` URIs, no style sheet, font or script file.
fn assert_self_contained(text: &str) {
    assert!(!text.contains("http"), "an address in the page");
    for (k, _) in text.match_indices("src=") {
        assert!(
            text[k..].starts_with("src=\"data:"),
            "{}",
            &text[k..k + 60.min(text.len() - k)]
        );
    }
    for bad in ["<link", "@import", "@font-face", "<iframe", "<object", "<embed"] {
        assert!(!text.contains(bad), "{bad} in the page");
    }
    // url(...) only for the figures' own clip paths.
    for (k, _) in text.match_indices("url(") {
        assert!(text[k..].starts_with("url(#"), "{}", &text[k..k + 40]);
    }
}

/// Checks every `data-key` cell of `doc` against `json`: the exact value,
/// and the number shown is that value times `data-scale` to the digits
/// shown. Returns how many cells.
fn assert_cells_equal(doc: &roxmltree::Document, json: &Value) -> usize {
    let mut n = 0;
    for td in doc.descendants().filter(|e| e.has_attribute("data-key")) {
        let key = td.attribute("data-key").unwrap();
        let written = td.attribute("data-value").unwrap();
        let scale: f64 = td.attribute("data-scale").unwrap().parse().unwrap();
        let shown = td.text().unwrap_or("").trim();
        let want = at(json, key).unwrap_or_else(|| panic!("{key}: not in the JSON"));
        match want.as_f64() {
            None => {
                assert!(want.is_null(), "{key}: {want}");
                assert_eq!((written, shown), ("null", "–"), "{key}");
            }
            Some(v) => {
                let got: f64 = written.parse().unwrap_or_else(|e| panic!("{key}: {written}: {e}"));
                assert_eq!(got.to_bits(), v.to_bits(), "{key}: page {written}, JSON {want}");
                let shown_v: f64 = shown.parse().unwrap_or_else(|e| panic!("{key}: shown {shown:?}: {e}"));
                // The last digit shown is rounded: half a unit in it.
                let digits = shown.split(['e', 'E']).next().unwrap();
                let decimals = digits.split('.').nth(1).map_or(0, str::len) as i32;
                let exp: i32 = shown.split(['e', 'E']).nth(1).map_or(0, |e| e.parse().unwrap());
                let half = 0.5 * 10f64.powi(exp - decimals) * (1.0 + 1e-9);
                assert!(
                    (shown_v - v * scale).abs() <= half + 1e-12 * (v * scale).abs(),
                    "{key}: shown {shown}, value {v} x {scale}"
                );
            }
        }
        n += 1;
    }
    n
}

#[test]
fn example1s_page_parses_names_nothing_outside_and_shows_the_summarys_numbers() {
    let dir = example1();
    let text = std::fs::read_to_string(dir.join("results.html")).unwrap();
    assert_self_contained(&text);
    let doc = parse(&text);
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let cells = assert_cells_equal(&doc, &summary);
    // Balance (7 checks), 3 walls x 9 numbers and the pooled row's 6, the
    // reference's 6, the fill's 9.
    assert!(cells >= 50, "{cells} numbers checked");
    for key in [
        "conservation.horizontal_wall_force_sum_over_weight",
        "walls.1.design.thrust_n_per_m",
        "walls.2.earth_pressure_coefficient.depth.median",
        "earth_pressure_coefficient_sides.aggregate",
        "reference.k0_jaky",
    ] {
        assert!(text.contains(&format!("data-key=\"{key}\"")), "{key} missing");
    }
    // The page is listed in the summary's files, before the summary.
    let files: Vec<&str> = summary["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(&files[files.len() - 2..], ["results.html", "summary.json"]);
    // The figures are inline SVG, the final state too: no image files.
    let svgs = doc.descendants().filter(|e| e.has_tag_name("svg")).count();
    assert_eq!(svgs, 5, "four figures and the final state");
    assert!(!text.contains("<img"));
    // The final state shows every particle (an ellipse, a circle for a
    // disc), and the frames
    // are Example 1's snapshots.
    let fin = doc.descendants().find(|e| e.attribute("id") == Some("final")).unwrap();
    let ellipses = fin
        .descendants()
        .filter(|e| e.has_tag_name("ellipse") || e.has_tag_name("circle"))
        .count();
    assert_eq!(ellipses, summary["particles"].as_u64().unwrap() as usize);
    let data = doc
        .descendants()
        .find(|e| e.attribute("id") == Some("playback-data"))
        .unwrap();
    let frames: Value = serde_json::from_str(data.text().unwrap()).unwrap();
    let snapshots = std::fs::read_dir(dir.join("vtk"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with("particles_")
        })
        .count();
    assert_eq!(frames["snapshots"].as_u64().unwrap() as usize, snapshots);
    let list = frames["frames"].as_array().unwrap();
    assert!(
        list.len() >= 2 && list.len() <= snapshots.max(2),
        "{} frames",
        list.len()
    );
    let last = list.last().unwrap();
    assert_eq!(last["p"].as_array().unwrap().len(), 3 * ellipses);
    assert!((last["t"].as_f64().unwrap() - summary["simulated_time_s"].as_f64().unwrap()).abs() < 1e-6);
    // The first frame is the start, the particles higher than at the end.
    let mean_y = |f: &Value| {
        let p = f["p"].as_array().unwrap();
        p.iter().skip(1).step_by(3).map(|v| v.as_f64().unwrap()).sum::<f64>() / (p.len() / 3) as f64
    };
    assert!(mean_y(&list[0]) > mean_y(last) + 100.0, "the fill settles");
}

#[test]
fn sabo_report_rebuilds_the_page_byte_for_byte() {
    let dir = example1();
    let copy = common::workdir("html", "report").join("ex1");
    copy_dir(dir, &copy);
    let before = std::fs::read(copy.join("results.html")).unwrap();
    std::fs::remove_file(copy.join("results.html")).unwrap();
    let out = sabo(&[os("report"), copy.as_os_str()], copy.parent().unwrap());
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        std::fs::read(copy.join("results.html")).unwrap() == before,
        "another page"
    );
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to.join(e.file_name()));
        } else {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// 2,000 discs dropped into a 4 m box, snapshots every 0.01 s.
const TWO_THOUSAND: &str = r#"// 2,000 discs, for the page's size.
(
    name: "two-thousand",
    material: (density: "2.69 gf/cm^3", youngs_modulus: "750 kgf/cm^2", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.577),
    frame: (rectangle: (width: "4 m", height: "4 m")),
    fill: [Lattice(grain: Circle(radius: "3 cm"), spacing: Gap(x: "1 cm", y: "1 cm"), count: 2000)],
    end: (time_limit: "0.2 s"),
    output: (vtk_interval: "0.01 s"),
)
"#;

/// The page stays small: Example 1's under 3 MB (docs/outputs.md gives
/// the sizes measured), a 2,000-particle run's playback capped
/// (frames fewer than its snapshots where they would pass the budget).
#[test]
fn the_pages_of_example1_and_of_a_2000_particle_run_stay_small() {
    let size = std::fs::metadata(example1().join("results.html")).unwrap().len();
    eprintln!("Example 1: results.html {size} bytes");
    assert!(size < 3_000_000, "Example 1's page is {size} bytes");
    let dir = common::workdir("html", "two-thousand");
    std::fs::write(dir.join("big.ron"), TWO_THOUSAND).unwrap();
    let out = sabo(
        &[os("run"), os("big.ron"), os("--out"), os("big"), os("--no-progress")],
        &dir,
    );
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(dir.join("big/results.html")).unwrap();
    eprintln!("2,000 particles: results.html {} bytes", text.len());
    assert!(
        text.len() < 4_000_000,
        "the 2,000-particle page is {} bytes",
        text.len()
    );
    let doc = parse(&text);
    let data = doc
        .descendants()
        .find(|e| e.attribute("id") == Some("playback-data"))
        .unwrap();
    let frames: Value = serde_json::from_str(data.text().unwrap()).unwrap();
    let n = frames["frames"].as_array().unwrap().len();
    assert_eq!(frames["snapshots"], 21, "0 to 0.2 s every 0.01 s");
    assert!((2..=21).contains(&n), "{n} frames");
    assert_eq!(frames["axes"].as_array().unwrap().len(), 2 * 2000);
}

#[test]
fn an_ensembles_page_links_every_members_page_and_shows_ensemble_json() {
    let dir = common::workdir("html", "ensemble");
    let base = common::sweep::BASE.replace(r#"time_limit: "1 s""#, r#"time_limit: "0.2 s""#);
    std::fs::write(dir.join("base.ron"), base).unwrap();
    let out = sabo(
        &[
            os("run"),
            os("base.ron"),
            os("--seeds"),
            os("2"),
            os("--out"),
            os("out"),
            os("--no-progress"),
        ],
        &dir,
    );
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(dir.join("out/results.html")).unwrap();
    assert_self_contained(&text);
    let doc = parse(&text);
    let e: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("out/ensemble.json")).unwrap()).unwrap();
    let cells = assert_cells_equal(&doc, &e);
    assert!(cells > 20, "{cells}");
    let links: Vec<&str> = doc
        .descendants()
        .filter_map(|a| a.attribute("href"))
        .filter(|h| h.ends_with("/results.html"))
        .collect();
    assert_eq!(links, ["seed-1/results.html", "seed-2/results.html"]);
    for l in links {
        assert!(dir.join("out").join(l).is_file(), "{l}");
    }
    // The bands and K by seed are inline.
    for stem in ["ensemble_wall_pressure", "ensemble_k_by_seed"] {
        assert!(text.contains(&format!("id=\"fig-{stem}\"")), "{stem}");
    }
}

/// The browser: `SABO_CHROMIUM`, else /usr/bin/chromium; none: `None`
/// (a failure with `SABO_REQUIRE_BROWSER=1`, as CI sets it).
fn browser() -> Option<PathBuf> {
    let found = std::env::var_os("SABO_CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| Some(PathBuf::from("/usr/bin/chromium")))
        .filter(|p| p.is_file());
    if found.is_none() {
        assert!(
            std::env::var("SABO_REQUIRE_BROWSER").as_deref() != Ok("1"),
            "SABO_REQUIRE_BROWSER=1 but no browser: set SABO_CHROMIUM or install chromium"
        );
    }
    found
}

/// Runs headless Chromium on `url` with `args`; its stdout and stderr.
fn chromium(browser: &Path, profile: &Path, args: &[&str], url: &str) -> (String, String) {
    let out = Command::new(browser)
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--no-first-run",
            "--force-device-scale-factor=1",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1280,1400",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(url)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The `name="..."` attribute of the element that has `id` in a dumped DOM.
fn attribute<'a>(dom: &'a str, tag: &str, name: &str) -> Option<&'a str> {
    let start = dom.find(&format!("<{tag}"))?;
    let element = &dom[start..start + dom[start..].find('>')?];
    let k = element.find(&format!(" {name}=\""))? + name.len() + 3;
    Some(&element[k..k + element[k..].find('"')?])
}

/// A PNG file as RGBA rows: width, height, pixels.
fn pixels(path: &Path) -> (usize, usize, Vec<[u8; 4]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| match c.len() {
            4 => [c[0], c[1], c[2], c[3]],
            3 => [c[0], c[1], c[2], 255],
            _ => [c[0], c[0], c[0], 255],
        })
        .collect();
    (info.width as usize, info.height as usize, px)
}

/// The pixels of the rectangle `x, y, w, h` (CSS px = device px here).
fn region(img: &(usize, usize, Vec<[u8; 4]>), rect: [usize; 4]) -> Vec<[u8; 4]> {
    let (w, h, px) = img;
    let mut out = Vec::new();
    for y in rect[1]..(rect[1] + rect[3]).min(*h) {
        for x in rect[0]..(rect[0] + rect[2]).min(*w) {
            out.push(px[y * w + x]);
        }
    }
    out
}

/// Not blank: at least `fraction` of the pixels are not white, in several
/// colours (the particles' fill and outline, the chains, the walls).
fn assert_drawn(px: &[[u8; 4]], fraction: f64, what: &str) {
    let ink = px.iter().filter(|p| p[0] < 240 || p[1] < 240 || p[2] < 240).count();
    let mut colours: Vec<[u8; 4]> = px.to_vec();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        ink as f64 >= fraction * px.len() as f64 && colours.len() >= 4,
        "{what}: {ink} of {} pixels drawn, {} colours",
        px.len(),
        colours.len()
    );
}

/// Pixels of the particles' fill (`#d9cdb0`, give or take the edges'
/// blending).
fn particle_pixels(px: &[[u8; 4]]) -> usize {
    let near = |v: u8, c: u8| v.abs_diff(c) <= 4;
    px.iter()
        .filter(|p| near(p[0], 0xd9) && near(p[1], 0xcd) && near(p[2], 0xb0))
        .count()
}

#[test]
fn a_headless_browser_plays_the_page_and_shows_the_final_state_without_scripts() {
    let Some(browser) = browser() else {
        eprintln!(
            "skipped: no browser (set SABO_CHROMIUM, or install chromium; SABO_REQUIRE_BROWSER=1 makes this a failure)"
        );
        return;
    };
    let page = std::fs::canonicalize(example1().join("results.html")).unwrap();
    let url = format!("file://{}", page.display());
    let work = common::workdir("html", "browser");
    let profile = work.join("profile");
    // Scripts on, at the end (the default) and at the start (#t=0).
    let mut states = Vec::new();
    for (name, hash) in [("end", ""), ("start", "#t=0")] {
        let (dom, log) = chromium(&browser, &profile, &["--dump-dom"], &format!("{url}{hash}"));
        assert_eq!(
            attribute(&dom, "html", "data-errors"),
            Some("0"),
            "script errors ({name})\n{log}"
        );
        for bad in [
            "Uncaught",
            "SyntaxError",
            "TypeError",
            "ReferenceError",
            "Not allowed to load",
        ] {
            assert!(!log.contains(bad), "{bad} in the console ({name}):\n{log}");
        }
        assert_eq!(attribute(&dom, "body", "data-playback"), Some("drawn"), "{name}");
        let frame: usize = attribute(&dom, "body", "data-frame").unwrap().parse().unwrap();
        let checksum = attribute(&dom, "body", "data-checksum").unwrap().to_string();
        let rect: Vec<usize> = attribute(&dom, "body", "data-canvas")
            .unwrap()
            .split(',')
            .map(|v| v.parse::<f64>().unwrap().round() as usize)
            .collect();
        assert!(
            dom.contains("<div id=\"final\" hidden"),
            "the final SVG gives way to the canvas ({name})"
        );
        let shot = work.join(format!("{name}.png"));
        chromium(
            &browser,
            &profile,
            &[&format!("--screenshot={}", shot.display())],
            &format!("{url}{hash}"),
        );
        let canvas = region(&pixels(&shot), [rect[0], rect[1], rect[2], rect[3]]);
        assert_drawn(&canvas, 0.1, name);
        assert!(particle_pixels(&canvas) >= 5000, "no particles on the canvas ({name})");
        states.push((frame, checksum, canvas));
    }
    assert_eq!(states[1].0, 0, "#t=0 shows the first frame");
    assert!(states[0].0 > 0, "the default is the last frame");
    assert_ne!(states[0].1, states[1].1, "the canvas' checksum changes with the slider");
    let differ = states[0].2.iter().zip(&states[1].2).filter(|(a, b)| a != b).count();
    assert!(
        differ * 50 >= states[0].2.len(),
        "{differ} pixels differ between the two frames"
    );
    // Scripts off. Headless Chromium's --dump-dom and --screenshot need
    // scripts themselves, so the page's scripts are switched off by a
    // content security policy put in a copy of the page: the browser runs
    // none of them, as with scripts off. The final state shows and the
    // player stays hidden.
    let text = std::fs::read_to_string(&page).unwrap();
    let off = |body: &str| {
        body.replacen(
            "<head>",
            "<head><meta http-equiv=\"Content-Security-Policy\" content=\"script-src 'none'\"/>",
            1,
        )
    };
    let no_scripts = work.join("no-scripts.html");
    std::fs::write(&no_scripts, off(&text)).unwrap();
    let url = format!("file://{}", no_scripts.display());
    let (dom, _) = chromium(&browser, &profile, &["--dump-dom"], &url);
    assert!(dom.contains("<div id=\"final\">"), "the final state is shown");
    assert!(dom.contains("<div id=\"player\" hidden"), "no player without scripts");
    assert_eq!(attribute(&dom, "body", "data-playback"), None, "a script ran");
    assert_eq!(attribute(&dom, "html", "data-errors"), None, "a script ran");
    let shot = work.join("no-scripts.png");
    chromium(&browser, &profile, &[&format!("--screenshot={}", shot.display())], &url);
    // The final SVG is drawn: the particles' fill colour, which nothing
    // else on the page uses (the page without that SVG has none of it).
    let img = pixels(&shot);
    let all = [0, 0, img.0, img.1];
    assert!(
        particle_pixels(&region(&img, all)) >= 5000,
        "no particles drawn without scripts"
    );
    let (a, b) = (
        text.find("<div id=\"final\">").unwrap(),
        text.find("<div id=\"player\"").unwrap(),
    );
    let stripped = work.join("stripped.html");
    std::fs::write(&stripped, off(&format!("{}{}", &text[..a], &text[b..]))).unwrap();
    let shot = work.join("stripped.png");
    let url = format!("file://{}", stripped.display());
    chromium(&browser, &profile, &[&format!("--screenshot={}", shot.display())], &url);
    let img = pixels(&shot);
    assert!(
        particle_pixels(&region(&img, all)) < 100,
        "the particles' colour elsewhere"
    );
}

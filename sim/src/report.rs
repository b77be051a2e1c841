//! Tables and plots of experiment rows: CSV (one row per data point),
//! Markdown (pivot tables a person reads) and a hand-written SVG plot
//! (grouped bars per environment, or one line panel per environment for a
//! sweep). All output is a pure function of the rows: same rows, same bytes.
use crate::experiment::{Row, Sweep};
use core::fmt::Write as _;

/// The CSV header (the first nine columns are the documented contract; the
/// loss columns are defined in `crate::loss`; `visibility_share_of_oracle`
/// is the row's visibility over the oracle camera's on the same data point,
/// empty when the oracle is not among the rows).
pub const CSV_HEADER: &str = "env,camera,targets,speed_ratio,runs,steps,visibility_mean,visibility_std,plan_us_median,plan_us_p99,distance_per_step,violations,goals_per_run,plan_us_median_seen,seen_step_fraction,blind_step_fraction,longest_blind_steps,reacquire_steps_median,runs_lost,camera_accel_p95,visibility_share_of_oracle";

/// A number in full (the shortest form that reads back as the same `f64`),
/// or an empty field when it is not finite.
fn opt(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// The oracle camera's row for the data point of `r`, if among `rows`.
fn oracle_of<'a>(rows: &'a [Row], r: &Row) -> Option<&'a Row> {
    rows.iter().find(|o| {
        o.camera == "oracle"
            && o.env == r.env
            && o.targets == r.targets
            && o.speed_ratio == r.speed_ratio
    })
}

/// `r`'s visibility as a share of the oracle's on the same data point
/// (NaN without an oracle row or when the oracle saw nothing).
pub fn share_of_oracle(rows: &[Row], r: &Row) -> f64 {
    match oracle_of(rows, r) {
        Some(o) if o.visibility_mean > 0.0 => r.visibility_mean / o.visibility_mean,
        _ => f64::NAN,
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The rows as CSV. Every number is written in full, so a table built from
/// the CSV (`--combine`) rounds exactly the values the direct one rounds.
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            csv_field(&r.env),
            csv_field(&r.camera),
            r.targets,
            r.speed_ratio,
            r.runs,
            r.steps,
            r.visibility_mean,
            r.visibility_std,
            r.plan_us_median,
            r.plan_us_p99,
            r.distance_per_step,
            r.violations,
            r.goals_per_run,
            r.plan_us_median_seen,
            r.seen_step_fraction,
            opt(r.blind_step_fraction),
            opt(r.longest_blind_steps),
            opt(r.reacquire_steps_median),
            r.runs_lost.map_or(String::new(), |x| x.to_string()),
            opt(r.camera_accel_p95),
            opt(share_of_oracle(rows, r)),
        );
    }
    s
}

fn uniq<T: PartialEq + Clone>(it: impl Iterator<Item = T>) -> Vec<T> {
    let mut v: Vec<T> = Vec::new();
    for x in it {
        if !v.contains(&x) {
            v.push(x);
        }
    }
    v
}

fn x_of(r: &Row, sweep: Sweep) -> String {
    match sweep {
        Sweep::None => String::new(),
        Sweep::Targets => r.targets.to_string(),
        Sweep::Speed => format!("{}", r.speed_ratio),
    }
}

/// Markdown: a visibility pivot (mean ± std), a planning-time pivot (median
/// µs per step), and the protocol line.
pub fn markdown(title: &str, rows: &[Row], sweep: Sweep) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# {title}\n");
    let protocols = uniq(rows.iter().map(|r| (r.runs, r.steps)));
    let mixed = protocols.len() > 1;
    if let [(runs, steps)] = protocols[..] {
        let _ = writeln!(s, "{runs} runs × {steps} steps per data point.\n");
    } else if mixed {
        let _ = writeln!(
            s,
            "The protocol differs between rows: see the last table.\n"
        );
    }
    let cams = uniq(rows.iter().map(|r| r.camera.clone()));
    let keys = uniq(rows.iter().map(|r| (r.env.clone(), x_of(r, sweep))));
    let xname = match sweep {
        Sweep::None => None,
        Sweep::Targets => Some("targets"),
        Sweep::Speed => Some("speed ratio"),
    };
    let table = |s: &mut String, head: &str, cell: &dyn Fn(&Row) -> String| {
        if !head.is_empty() {
            let _ = writeln!(s, "## {head}\n");
        }
        let _ = write!(s, "| env |");
        if let Some(x) = xname {
            let _ = write!(s, " {x} |");
        }
        for c in &cams {
            let _ = write!(s, " {c} |");
        }
        s.push('\n');
        let ncol = cams.len() + 1 + xname.is_some() as usize;
        s.push('|');
        for i in 0..ncol {
            s.push_str(if i == 0 { "---|" } else { "--:|" });
        }
        s.push('\n');
        for (env, x) in &keys {
            let _ = write!(s, "| {env} |");
            if xname.is_some() {
                let _ = write!(s, " {x} |");
            }
            for c in &cams {
                match rows
                    .iter()
                    .find(|r| &r.env == env && &x_of(r, sweep) == x && &r.camera == c)
                {
                    Some(r) => {
                        let _ = write!(s, " {} |", cell(r));
                    }
                    None => s.push_str(" – |"),
                }
            }
            s.push('\n');
        }
        s.push('\n');
    };
    table(
        &mut s,
        "Normalized visibility (mean ± std over runs)",
        &|r| format!("{:.3} ± {:.3}", r.visibility_mean, r.visibility_std),
    );
    table(
        &mut s,
        "Planning time per step (median µs; p99 in brackets)",
        &|r| format!("{} ({})", fmt_us(r.plan_us_median), fmt_us(r.plan_us_p99)),
    );
    table(
        &mut s,
        "Planning time per step while seeing at least one target (median µs)",
        &|r| {
            format!(
                "{} ({:.0}% of steps)",
                fmt_us(r.plan_us_median_seen),
                100.0 * r.seen_step_fraction
            )
        },
    );
    table(&mut s, "Camera distance per step (world units)", &|r| {
        format!("{:.3}", r.distance_per_step)
    });
    if rows.iter().any(|r| r.camera == "oracle") {
        table(
            &mut s,
            "Visibility as a share of the oracle camera's (same flocks)",
            &|r| {
                let x = share_of_oracle(rows, r);
                if !x.is_finite() {
                    "–".into()
                } else if mixed_protocol(rows, r) {
                    format!(
                        "{x:.3} (oracle at {} × {})",
                        oracle_of(rows, r).map_or(0, |o| o.runs),
                        oracle_of(rows, r).map_or(0, |o| o.steps)
                    )
                } else {
                    format!("{x:.3}")
                }
            },
        );
    }
    let _ = writeln!(
        s,
        "## Loss and smoothness\n\nPer cell: share of blind steps (no target in view) · mean longest blind streak (steps) · \
         median steps to see a target again after losing all (– never) · runs lost (blind over their last 1,000 steps or last tenth) · \
         95th percentile of the camera's change of velocity per step (world units/step²).\n"
    );
    // The heading and legend are written above; the table follows.
    table(&mut s, "", &|r| {
        format!(
            "{} · {} · {} · {} · {}",
            fmt_opt(r.blind_step_fraction, 3),
            fmt_opt(r.longest_blind_steps, 0),
            fmt_opt(r.reacquire_steps_median, 0),
            r.runs_lost
                .map_or("–".to_string(), |x| format!("{x}/{}", r.runs)),
            fmt_opt(r.camera_accel_p95, 3)
        )
    });
    if mixed {
        table(&mut s, "Protocol (runs × steps per data point)", &|r| {
            format!("{} × {}", r.runs, r.steps)
        });
    }
    let viol: u64 = rows.iter().map(|r| r.violations).sum();
    let _ = writeln!(
        s,
        "Camera moves corrected by the simulator (too fast or into an obstacle), all rows: {viol}."
    );
    s
}

/// `x` with `digits` decimals, `–` when not finite.
fn fmt_opt(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "–".into()
    }
}

/// Does the oracle row of `r`'s data point use another protocol than `r`?
fn mixed_protocol(rows: &[Row], r: &Row) -> bool {
    oracle_of(rows, r).is_some_and(|o| (o.runs, o.steps) != (r.runs, r.steps))
}

fn fmt_us(x: f64) -> String {
    if !x.is_finite() {
        "–".into()
    } else if x >= 100.0 {
        format!("{x:.0}")
    } else if x >= 10.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.2}")
    }
}

/// A colour per camera name (stable across plots).
pub fn camera_colour(name: &str) -> &'static str {
    match name {
        "reactive" => "#8c8c8c",
        "io-25" => "#e6a23c",
        "io-50" => "#b5651d",
        "var" => "#9b59b6",
        "mtr-noghost" => "#5dade2",
        "mtr-nosearch" => "#76d7c4",
        "mtr" => "#1f5fbf",
        "upper" => "#27ae60",
        "oracle" => "#222222",
        _ => "#c0392b",
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The SVG plot of the rows.
pub fn svg(title: &str, rows: &[Row], sweep: Sweep) -> String {
    match sweep {
        Sweep::None => bars(title, rows),
        _ => lines(title, rows, sweep),
    }
}

/// Font size (px) that fits `title` into `room` px: 15 px, or smaller for
/// long titles (sans-serif glyphs average ≈ 0.56 em).
fn title_font_size(title: &str, room: f64) -> f64 {
    let n = title.chars().count().max(1) as f64;
    (room / (0.56 * n)).clamp(8.0, 15.0)
}

fn bars(title: &str, rows: &[Row]) -> String {
    let envs = uniq(rows.iter().map(|r| r.env.clone()));
    let cams = uniq(rows.iter().map(|r| r.camera.clone()));
    let bw = 14.0;
    let gw = bw * cams.len() as f64 + 24.0;
    let (ml, mt, ph) = (60.0, 50.0, 260.0);
    let w = ml + gw * envs.len() as f64 + 150.0;
    let h = mt + ph + 60.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="100%" height="100%" fill="white"/><text x="{ml}" y="24" font-size="{:.1}">{}</text>"#,
        title_font_size(title, w - ml - 8.0),
        esc(title)
    );
    axis_y(&mut s, ml, mt, ph, gw * envs.len() as f64);
    for (ei, env) in envs.iter().enumerate() {
        let gx = ml + ei as f64 * gw + 12.0;
        for (ci, cam) in cams.iter().enumerate() {
            let Some(r) = rows.iter().find(|r| &r.env == env && &r.camera == cam) else {
                continue;
            };
            let v = r.visibility_mean.clamp(0.0, 1.0);
            let x = gx + ci as f64 * bw;
            let y = mt + ph * (1.0 - v);
            let _ = writeln!(
                s,
                r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{}"><title>{} {}: {:.3} ± {:.3}</title></rect>"#,
                bw - 2.0,
                ph * v,
                camera_colour(cam),
                esc(env),
                esc(cam),
                r.visibility_mean,
                r.visibility_std
            );
            let lo = (r.visibility_mean - r.visibility_std).clamp(0.0, 1.0);
            let hi = (r.visibility_mean + r.visibility_std).clamp(0.0, 1.0);
            let cx = x + (bw - 2.0) / 2.0;
            let _ = writeln!(
                s,
                r#"<line x1="{cx:.1}" x2="{cx:.1}" y1="{:.1}" y2="{:.1}" stroke="black" stroke-width="1"/>"#,
                mt + ph * (1.0 - lo),
                mt + ph * (1.0 - hi)
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            gx + bw * cams.len() as f64 / 2.0,
            mt + ph + 18.0,
            esc(env)
        );
    }
    legend(&mut s, &cams, ml + gw * envs.len() as f64 + 20.0, mt);
    s.push_str("</svg>\n");
    s
}

fn axis_y(s: &mut String, x: f64, top: f64, h: f64, w: f64) {
    for i in 0..=5 {
        let v = i as f64 / 5.0;
        let y = top + h * (1.0 - v);
        let _ = writeln!(
            s,
            r##"<line x1="{x}" x2="{:.1}" y1="{y:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{v:.1}</text>"##,
            x + w,
            x - 6.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<line x1="{x}" x2="{x}" y1="{top}" y2="{:.1}" stroke="black"/>"#,
        top + h
    );
    let _ = writeln!(
        s,
        r#"<text transform="translate({:.1},{:.1}) rotate(-90)" text-anchor="middle">normalized visibility</text>"#,
        x - 38.0,
        top + h / 2.0
    );
}

fn legend(s: &mut String, cams: &[String], x: f64, y: f64) {
    for (i, c) in cams.iter().enumerate() {
        let yy = y + i as f64 * 18.0;
        let _ = writeln!(
            s,
            r#"<rect x="{x:.1}" y="{yy:.1}" width="12" height="12" fill="{}"/><text x="{:.1}" y="{:.1}">{}</text>"#,
            camera_colour(c),
            x + 18.0,
            yy + 10.0,
            esc(c)
        );
    }
}

fn lines(title: &str, rows: &[Row], sweep: Sweep) -> String {
    let envs = uniq(rows.iter().map(|r| r.env.clone()));
    let cams = uniq(rows.iter().map(|r| r.camera.clone()));
    let xv = |r: &Row| {
        if sweep == Sweep::Targets {
            r.targets as f64
        } else {
            r.speed_ratio as f64
        }
    };
    let xs = uniq(rows.iter().map(|r| xv(r).to_bits()));
    let xmin = xs
        .iter()
        .map(|b| f64::from_bits(*b))
        .fold(f64::INFINITY, f64::min);
    let xmax = xs
        .iter()
        .map(|b| f64::from_bits(*b))
        .fold(f64::NEG_INFINITY, f64::max);
    let span = if xmax > xmin { xmax - xmin } else { 1.0 };
    let (pw, ph, gap, ml, mt) = (230.0, 220.0, 70.0, 60.0, 50.0);
    let w = ml + (pw + gap) * envs.len() as f64 + 130.0;
    let h = mt + ph + 70.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="100%" height="100%" fill="white"/><text x="{ml}" y="24" font-size="{:.1}">{}</text>"#,
        title_font_size(title, w - ml - 8.0),
        esc(title)
    );
    for (ei, env) in envs.iter().enumerate() {
        let px = ml + ei as f64 * (pw + gap);
        axis_y(&mut s, px, mt, ph, pw);
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="13">{}</text>"#,
            px + pw / 2.0,
            mt - 8.0,
            esc(env)
        );
        for b in &xs {
            let x = f64::from_bits(*b);
            let sx = px + pw * (x - xmin) / span;
            let _ = writeln!(
                s,
                r#"<text x="{sx:.1}" y="{:.1}" text-anchor="middle">{x}</text>"#,
                mt + ph + 16.0
            );
        }
        let xl = if sweep == Sweep::Targets {
            "targets"
        } else {
            "target speed / camera speed"
        };
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{xl}</text>"#,
            px + pw / 2.0,
            mt + ph + 34.0
        );
        for cam in &cams {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| &r.env == env && &r.camera == cam)
                .map(|r| (xv(r), r.visibility_mean.clamp(0.0, 1.0)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let path: Vec<String> = pts
                .iter()
                .map(|(x, v)| {
                    format!(
                        "{:.1},{:.1}",
                        px + pw * (x - xmin) / span,
                        mt + ph * (1.0 - v)
                    )
                })
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="2"/>"#,
                path.join(" "),
                camera_colour(cam)
            );
            for (x, v) in &pts {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{}"><title>{} {} x={}: {:.3}</title></circle>"#,
                    px + pw * (x - xmin) / span,
                    mt + ph * (1.0 - v),
                    camera_colour(cam),
                    esc(env),
                    esc(cam),
                    x,
                    v
                );
            }
        }
    }
    legend(&mut s, &cams, ml + (pw + gap) * envs.len() as f64, mt);
    s.push_str("</svg>\n");
    s
}

/// Parses a CSV written by [`csv`] (or by an older version with fewer
/// trailing columns, which read as NaN / 0). Every line has the header's
/// number of fields; the keys and the measured values must be what a run
/// can give — a non-empty environment and camera, whole `targets`, `runs`
/// and `steps` of at least 1, a positive `speed_ratio`, `visibility_mean`
/// in `0..=1`, a non-negative `visibility_std` and `plan_us_median` — and
/// the other columns, where not empty, a non-negative number (a fraction
/// at most 1); at least one data line.
pub fn parse_csv(text: &str) -> Result<Vec<Row>, String> {
    let records = csv_records(text)?;
    let mut lines = records.iter();
    let header: Vec<&str> = lines
        .next()
        .ok_or("empty CSV")?
        .1
        .iter()
        .map(String::as_str)
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    for need in [
        "env",
        "camera",
        "targets",
        "speed_ratio",
        "runs",
        "steps",
        "visibility_mean",
        "visibility_std",
        "plan_us_median",
    ] {
        if col(need).is_none() {
            return Err(format!("CSV header lacks the column `{need}`"));
        }
    }
    let mut rows = Vec::new();
    for (at, fields) in lines {
        let at = *at;
        if fields.len() == 1 && fields[0].trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = fields.iter().map(String::as_str).collect();
        if f.len() != header.len() {
            return Err(format!(
                "line {at}: expected {} fields as the header has, found {}",
                header.len(),
                f.len()
            ));
        }
        let get = |name: &str| col(name).and_then(|c| f.get(c).copied());
        let bad = |name: &str, what: &str, v: &str| {
            format!("line {at}: column `{name}`: expected {what}, got `{v}`")
        };
        // Empty or absent: NaN (a column an older version did not write).
        let num = |name: &str| -> Result<f64, String> {
            match get(name) {
                None => Ok(f64::NAN),
                Some(v) if v.trim().is_empty() => Ok(f64::NAN),
                Some(v) => v
                    .trim()
                    .parse::<f64>()
                    .map_err(|_| bad(name, "a number", v)),
            }
        };
        // Where given, at least 0 (and at most `max`).
        let measure = |name: &str, max: f64| -> Result<f64, String> {
            let v = num(name)?;
            if v.is_nan() || (0.0..=max).contains(&v) {
                Ok(v)
            } else if max == f64::MAX {
                Err(bad(name, "a number of at least 0", get(name).unwrap_or("")))
            } else {
                Err(bad(
                    name,
                    &format!("a number from 0 to {max}"),
                    get(name).unwrap_or(""),
                ))
            }
        };
        let required = |name: &str, what: &str, ok: &dyn Fn(f64) -> bool| -> Result<f64, String> {
            let v = num(name)?;
            if ok(v) {
                Ok(v)
            } else {
                Err(bad(name, what, get(name).unwrap_or("")))
            }
        };
        let whole = |name: &str| -> Result<u32, String> {
            let ok = |v: f64| v >= 1.0 && v <= f64::from(u32::MAX) && v.fract() == 0.0;
            required(name, "a whole number of at least 1", &ok).map(|v| v as u32)
        };
        let key = |name: &str| -> Result<String, String> {
            match get(name).map(str::trim) {
                Some(v) if !v.is_empty() => Ok(v.to_string()),
                _ => Err(format!("line {at}: column `{name}` is empty")),
            }
        };
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let share = |v: f64| (0.0..=1.0).contains(&v);
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        rows.push(Row {
            env: key("env")?,
            camera: key("camera")?,
            targets: whole("targets")?,
            speed_ratio: required("speed_ratio", "a positive number", &positive)? as f32,
            runs: whole("runs")?,
            steps: whole("steps")?,
            visibility_mean: required("visibility_mean", "a number from 0 to 1", &share)?,
            visibility_std: required("visibility_std", "a number of at least 0", &non_negative)?,
            plan_us_median: required("plan_us_median", "a number of at least 0", &non_negative)?,
            plan_us_p99: measure("plan_us_p99", f64::MAX)?,
            distance_per_step: measure("distance_per_step", f64::MAX)?,
            violations: measure("violations", f64::MAX)
                .map(|v| if v.is_finite() { v as u64 } else { 0 })?,
            goals_per_run: measure("goals_per_run", f64::MAX)?,
            plan_us_median_seen: measure("plan_us_median_seen", f64::MAX)?,
            seen_step_fraction: measure("seen_step_fraction", 1.0)?,
            blind_step_fraction: measure("blind_step_fraction", 1.0)?,
            longest_blind_steps: measure("longest_blind_steps", f64::MAX)?,
            reacquire_steps_median: measure("reacquire_steps_median", f64::MAX)?,
            runs_lost: {
                let v = measure("runs_lost", f64::MAX)?;
                v.is_finite().then_some(v as u32)
            },
            camera_accel_p95: measure("camera_accel_p95", f64::MAX)?,
        });
    }
    if rows.is_empty() {
        return Err("no data lines after the header".into());
    }
    Ok(rows)
}

/// The records of a CSV text as [`csv`] writes them (RFC 4180: a field in
/// double quotes may hold commas, line breaks and doubled quotes), each
/// with the line it starts on (1 for the first).
fn csv_records(text: &str) -> Result<Vec<(usize, Vec<String>)>, String> {
    let mut records = Vec::new();
    let (mut fields, mut field) = (Vec::new(), String::new());
    let (mut line, mut start) = (1usize, 1usize);
    let mut chars = text.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => {
                if c == '\n' {
                    line += 1;
                }
                field.push(c);
            }
            (false, '"') if field.is_empty() => quoted = true,
            (false, ',') => fields.push(core::mem::take(&mut field)),
            (false, '\n') => {
                if field.ends_with('\r') {
                    field.pop();
                }
                fields.push(core::mem::take(&mut field));
                records.push((start, core::mem::take(&mut fields)));
                line += 1;
                start = line;
            }
            (false, c) => field.push(c),
        }
    }
    if quoted {
        return Err(format!("line {start}: a quoted field is not closed"));
    }
    if !field.is_empty() || !fields.is_empty() {
        fields.push(field);
        records.push((start, fields));
    }
    Ok(records)
}

/// Orders rows from several files: environments in first-seen order, then
/// the sweep value, then cameras in the paper's order.
pub fn sort_rows(rows: &mut [Row]) {
    let envs = uniq(rows.iter().map(|r| r.env.clone()));
    use crate::experiment::CameraKind as K;
    let cam_rank = |c: &str| match K::parse(c) {
        Some(K::Reactive) => (0, 0),
        Some(K::Io(k)) => (1, k),
        Some(K::Var) => (2, 0),
        Some(K::MtrNoGhost) => (3, 0),
        Some(K::MtrNoSearch) => (3, 1),
        Some(K::Mtr) => (4, 0),
        Some(K::Upper) => (5, 0),
        Some(K::Oracle) => (6, 0),
        None => (7, 0),
    };
    rows.sort_by(|a, b| {
        let ea = envs.iter().position(|e| *e == a.env);
        let eb = envs.iter().position(|e| *e == b.env);
        ea.cmp(&eb)
            .then(a.targets.cmp(&b.targets))
            .then(a.speed_ratio.total_cmp(&b.speed_ratio))
            .then(cam_rank(&a.camera).cmp(&cam_rank(&b.camera)))
            .then(a.camera.cmp(&b.camera))
    });
}

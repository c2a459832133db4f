//! The three panels: the curves D_p(τ4) and Q(τ4) with R_fc and R_edge (Figs. 4a, 5a), the
//! object with its fingers (Figs. 4b, 5b), and the force space (wrench mode).

use super::*;

/// "D1"… labels of the faces opposite fixed fingers 1–3.
pub(super) const CURVE_NAMES: [&str; 5] = ["D1", "D2", "D3", "D0", "Q"];

/// Colour, dash pattern and width of each curve: distinguishable in greyscale by the dashes.
pub(super) const CURVE_STYLE: [(&str, &str, f64); 5] = [
    ("#1f5fa8", "", 1.8),
    ("#c0392b", "9 5", 1.8),
    ("#1e8449", "2 3", 2.2),
    ("#7d3c98", "10 4 2 4", 1.8),
    ("#000000", "", 3.6),
];

pub(super) fn curve_style(i: usize) -> String {
    let (c, dash, w) = CURVE_STYLE[i];
    let mut a = format!(
        "fill=\"none\" stroke=\"{c}\" stroke-width=\"{}\" stroke-linejoin=\"round\"",
        num(w, 1)
    );
    if !dash.is_empty() {
        let _ = write!(a, " stroke-dasharray=\"{dash}\"");
    }
    a
}

pub(super) fn curve_panel(s: &mut Svg, input: &PlotInput) {
    let sol = input.solution;
    let c = curves(input);
    let a = c.axes;
    let _ = writeln!(
        s.out,
        "<g id=\"curve-panel\" data-tau-min=\"{}\" data-tau-max=\"{}\" data-dist-min=\"{}\" \
         data-dist-max=\"{}\" data-left=\"{}\" data-right=\"{}\" data-bottom=\"{}\" data-top=\"{}\">",
        num(a.tau[0], 6),
        num(a.tau[1], 6),
        num(a.dist[0], 6),
        num(a.dist[1], 6),
        px(a.x[0]),
        px(a.x[1]),
        px(a.y[0]),
        px(a.y[1]),
    );
    // Panel title (the case of Proposition 3).
    let cx = 0.5 * (PLOT_LEFT + PLOT_RIGHT);
    // The case of the optimum: without force closure there is none (the record's `case` is
    // null), whatever Proposition 3's classification of the fixed fingers says.
    let title = match sol.class.filter(|_| sol.force_closure()) {
        Some(cl) => format!("Case {}: distances to the faces of P_w", cl.case.number()),
        None => "Distances to the faces of P_w".to_string(),
    };
    s.text(
        cx,
        56.0,
        "id=\"curve-title\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\"",
        &title,
    );
    if let Some(cl) = sol.class {
        let kind = match sol.r_fc.map(|r| r.kind()) {
            Some(crate::method::range::RangeType::Limited) => "limited",
            _ => "infinite",
        };
        // Proposition 3: Cases 1 and 2 have C_ij ≥ Q_f, Cases 3 and 4 C_ij < Q_f.
        let rel = if cl.case.number() <= 2 {
            "\u{2265}"
        } else {
            "<"
        };
        s.text(
            cx,
            74.0,
            "text-anchor=\"middle\" font-size=\"13\" fill=\"#333333\"",
            &format!(
                "C{}{} = {} {rel} Q_f = {}, R_fc {kind}",
                cl.pair[0] + 1,
                cl.pair[1] + 1,
                num(cl.c_ij, 4),
                num(cl.q_f, 4)
            ),
        );
    }
    // Clip region and frame.
    let top = a.y[1];
    let (w, h) = (PLOT_RIGHT - PLOT_LEFT, PLOT_BOTTOM - top);
    let _ = writeln!(
        s.out,
        "<clipPath id=\"plot-clip\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
        px(PLOT_LEFT),
        px(top),
        px(w),
        px(h)
    );
    // R_fc band.
    let clamp_x = |t: f64| t.clamp(a.tau[0], a.tau[1]);
    if let Some(r) = sol.r_fc {
        let (t0, t1) = (clamp_x(r.range.min), clamp_x(r.range.max));
        if t1 > t0 {
            let (x0, x1) = (a.map(t0, 0.0)[0], a.map(t1, 0.0)[0]);
            let _ = writeln!(
                s.out,
                "<rect id=\"band-rfc\" data-min=\"{}\" data-max=\"{}\" x=\"{}\" y=\"{}\" \
                 width=\"{}\" height=\"{}\" fill=\"#d6e6f5\"/>",
                num(r.range.min, 6),
                num(r.range.max, 6),
                px(x0),
                px(top),
                px(x1 - x0),
                px(h)
            );
            s.text(
                x0 + 4.0,
                top + 14.0,
                "font-size=\"12\" fill=\"#2c5a85\"",
                "R_fc",
            );
        }
    }
    // Grid and ticks.
    let (xt, xd) = ticks(a.tau[0], a.tau[1], 7.0);
    let (yt, yd) = ticks(a.dist[0], a.dist[1], 6.0);
    s.raw("<g id=\"grid\" stroke=\"#e3e3e3\" stroke-width=\"1\">\n");
    for &t in &xt {
        let x = a.map(t, 0.0)[0];
        s.line([x, top], [x, PLOT_BOTTOM], "");
    }
    for &d in &yt {
        let y = a.map(a.tau[0], d)[1];
        s.line([PLOT_LEFT, y], [PLOT_RIGHT, y], "");
    }
    s.raw("</g>\n");
    // The zero line.
    if a.dist[0] < 0.0 {
        let y = a.map(a.tau[0], 0.0)[1];
        s.line(
            [PLOT_LEFT, y],
            [PLOT_RIGHT, y],
            "id=\"zero-line\" stroke=\"#777777\" stroke-width=\"1\"",
        );
    }
    // The curves: one path each, clipped to the plot area.
    s.raw("<g clip-path=\"url(#plot-clip)\">\n");
    let lim = [
        a.dist[0] - (a.dist[1] - a.dist[0]),
        a.dist[1] + (a.dist[1] - a.dist[0]),
    ];
    let mut drawn: Vec<[f64; 2]> = Vec::with_capacity(5 * c.taus.len());
    for (i, name) in CURVE_NAMES.iter().enumerate() {
        let mut d = String::with_capacity(c.taus.len() * 16);
        for (k, &t) in c.taus.iter().enumerate() {
            let v = c.value(i, t).clamp(lim[0], lim[1]);
            let p = a.map(t, v);
            drawn.push(p);
            let _ = write!(
                d,
                "{}{} {}",
                if k == 0 { "M" } else { " L" },
                px(p[0]),
                px(p[1])
            );
        }
        let _ = writeln!(
            s.out,
            "<path id=\"curve-{name}\" class=\"curve\" {} d=\"{d}\"/>",
            curve_style(i)
        );
    }
    s.raw("</g>\n");
    // Frame, ticks and labels.
    let _ = writeln!(
        s.out,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333333\" \
         stroke-width=\"1\"/>",
        px(PLOT_LEFT),
        px(top),
        px(w),
        px(h)
    );
    s.raw("<g id=\"ticks\" stroke=\"#333333\" stroke-width=\"1\">\n");
    for &t in &xt {
        let x = a.map(t, 0.0)[0];
        s.line([x, PLOT_BOTTOM], [x, PLOT_BOTTOM - 5.0], "");
    }
    for &d in &yt {
        let y = a.map(a.tau[0], d)[1];
        s.line([PLOT_LEFT, y], [PLOT_LEFT + 5.0, y], "");
    }
    s.raw("</g>\n");
    let label_y = BAR_TOP + BAR_HEIGHT + 16.0;
    for &t in &xt {
        let x = a.map(t, 0.0)[0];
        s.text(
            x,
            label_y,
            "text-anchor=\"middle\" font-size=\"13\"",
            &num(t, xd),
        );
    }
    for &d in &yt {
        let y = a.map(a.tau[0], d)[1];
        s.text(
            PLOT_LEFT - 6.0,
            y + 4.5,
            "text-anchor=\"end\" font-size=\"13\"",
            &num(d, yd),
        );
    }
    // The τ4 tick row's name, left of it (the y-axis labels are above, beside the plot).
    s.text(
        PLOT_LEFT - 22.0,
        label_y,
        "id=\"x-label\" text-anchor=\"end\" font-size=\"15\"",
        "\u{3c4}4",
    );
    // Polygon mode: a secondary axis under the τ4 labels, the position `at` along the fourth
    // edge (τ4 is affine in it, §III-C: τ4 = τ_start + at (τ_end − τ_start)).
    if let Some(pp) = &input.polygon
        && (pp.fourth.tau_end - pp.fourth.tau_start).abs() > 0.0
    {
        let f4 = &pp.fourth;
        let (at_ticks, at_dec) = ticks(0.0, 1.0, 5.0);
        let _ = writeln!(
            s.out,
            "<g id=\"at-axis\" data-edge=\"{}\" font-size=\"12\" fill=\"#935116\" \
             text-anchor=\"middle\">",
            f4.edge
        );
        for &at in &at_ticks {
            let t = f4.tau_start + at * (f4.tau_end - f4.tau_start);
            if t < a.tau[0] || t > a.tau[1] {
                continue;
            }
            let x = a.map(t, 0.0)[0];
            s.line(
                [x, BAR_TOP + BAR_HEIGHT],
                [x, BAR_TOP + BAR_HEIGHT + 3.0],
                "stroke=\"#935116\" stroke-width=\"1\"",
            );
            let _ = writeln!(
                s.out,
                "<text class=\"at-tick\" data-at=\"{}\" data-tau=\"{}\" x=\"{}\" y=\"{}\">{}</text>",
                num(at, 6),
                num(t, 6),
                px(x),
                px(label_y + 17.0),
                num(at, at_dec)
            );
        }
        s.text(
            PLOT_LEFT - 22.0,
            label_y + 17.0,
            "id=\"x-label-at\" text-anchor=\"end\"",
            &format!("at on e{}", f4.edge),
        );
        s.raw("</g>\n");
    }
    let ylx = PLOT_LEFT - 52.0;
    let yly = 0.5 * (top + PLOT_BOTTOM);
    let _ = writeln!(
        s.out,
        "<text id=\"y-label\" x=\"{x}\" y=\"{y}\" text-anchor=\"middle\" font-size=\"15\" \
         transform=\"rotate(-90 {x} {y})\">distance</text>",
        x = px(ylx),
        y = px(yly)
    );
    // R_edge and R_edge ∩ R_fc bars under the axis.
    let e = sol.r_edge;
    let (x0, x1) = (a.map(e.min, 0.0)[0], a.map(e.max, 0.0)[0]);
    let _ = writeln!(
        s.out,
        "<rect id=\"band-redge\" data-min=\"{}\" data-max=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" \
         height=\"{}\" fill=\"#f5cba7\" stroke=\"#935116\" stroke-width=\"1\"/>",
        num(e.min, 6),
        num(e.max, 6),
        px(x0),
        px(BAR_TOP),
        px((x1 - x0).max(1.0)),
        px(BAR_HEIGHT)
    );
    if let Some(f) = sol.feasible {
        let (x0, x1) = (a.map(f.min, 0.0)[0], a.map(f.max, 0.0)[0]);
        let _ = writeln!(
            s.out,
            "<rect id=\"feasible-tau\" data-min=\"{}\" data-max=\"{}\" x=\"{}\" y=\"{}\" \
             width=\"{}\" height=\"{}\" fill=\"#222222\"/>",
            num(f.min, 6),
            num(f.max, 6),
            px(x0),
            px(BAR_TOP),
            px((x1 - x0).max(2.0)),
            px(BAR_HEIGHT)
        );
    }
    // The optimum, or the note.
    if let Some(&Grasp {
        tau: t, quality: q, ..
    }) = sol.grasp()
    {
        let p = a.map(t, q);
        let base = a.map(t, a.dist[0].max(0.0));
        s.line(
            p,
            [base[0], PLOT_BOTTOM],
            "id=\"optimum-guide\" stroke=\"#555555\" stroke-width=\"1\" stroke-dasharray=\"2 3\"",
        );
        let _ = writeln!(
            s.out,
            "<circle id=\"optimum\" data-tau=\"{}\" data-q=\"{}\" cx=\"{}\" cy=\"{}\" r=\"6\" \
             fill=\"#ffffff\" stroke=\"#000000\" stroke-width=\"2\"/>",
            num(t, 6),
            num(q, 6),
            px(p[0]),
            px(p[1])
        );
        let label = format!("\u{3c4}4 = {}, Q = {}", num(t, 4), num(q, 4));
        let plateau = sol
            .plateau()
            .map(|pl| format!("plateau {} to {}", num(pl.min, 4), num(pl.max, 4)));
        // The label box: the candidate position (around the marker, inside the plot) that
        // covers the fewest curve points; ties go to the first (above, centred).
        let width = text_width(&label, 14.0, true)
            .max(plateau.as_ref().map_or(0.0, |l| text_width(l, 13.0, false)));
        let height = if plateau.is_some() { 38.0 } else { 21.0 };
        let mut cands = Vec::with_capacity(24);
        for gap in [10.0, 36.0, 72.0] {
            cands.extend([
                (p[0] - 0.5 * width, p[1] - gap - 2.0 - height),
                (p[0] + gap, p[1] - gap - height),
                (p[0] - gap - width, p[1] - gap - height),
                (p[0] - 0.5 * width, p[1] + gap + 2.0),
                (p[0] + gap, p[1] + gap),
                (p[0] - gap - width, p[1] + gap),
            ]);
        }
        // Far from the marker if need be: the plot's corners.
        cands.extend([
            (PLOT_LEFT, top),
            (PLOT_RIGHT - width, top),
            (PLOT_LEFT, PLOT_BOTTOM - height),
            (PLOT_RIGHT - width, PLOT_BOTTOM - height),
        ]);
        let mut best = (usize::MAX, 0.0, 0.0);
        for (x, y) in cands {
            let x = x.clamp(PLOT_LEFT + 4.0, PLOT_RIGHT - 4.0 - width);
            let y = y.clamp(top + 4.0, PLOT_BOTTOM - 4.0 - height);
            // Every piece of every curve that passes through the box (with a 4-pixel margin)
            // counts — not only the sampled points, which a steep curve crosses between.
            let r = [x - 4.0, y - 4.0, x + width + 4.0, y + height + 4.0];
            let n = c.taus.len();
            let crossings = |curve: &[[f64; 2]]| {
                curve
                    .windows(2)
                    .filter(|w| segment_meets_rect(w[0], w[1], r))
                    .count()
            };
            // Covering Q (the last curve drawn) costs most.
            let mut score = 0;
            for (i, curve) in drawn.chunks(n.max(1)).enumerate() {
                score += crossings(curve) * if i + 1 == CURVE_NAMES.len() { 5 } else { 1 };
            }
            // Never over the marker itself.
            if (p[0] - (x + 0.5 * width)).abs() < 0.5 * width + 8.0
                && (p[1] - (y + 0.5 * height)).abs() < 0.5 * height + 8.0
            {
                score += 10_000;
            }
            if score < best.0 {
                best = (score, x, y);
            }
        }
        let (_, bx, by) = best;
        let _ = writeln!(
            s.out,
            "<rect id=\"optimum-label-bg\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" \
             rx=\"3\" fill=\"#ffffff\" fill-opacity=\"0.85\"/>",
            px(bx),
            px(by),
            px(width),
            px(height)
        );
        let (lx, ly) = (bx + 0.0, by + 16.0);
        let halo = "stroke=\"#ffffff\" stroke-width=\"4\" stroke-linejoin=\"round\" \
                    paint-order=\"stroke\"";
        s.text(
            lx,
            ly,
            &format!("id=\"optimum-label\" font-size=\"14\" font-weight=\"bold\" {halo}"),
            &label,
        );
        if let Some(pl) = plateau {
            s.text(
                lx,
                ly + 17.0,
                &format!("id=\"plateau-label\" font-size=\"13\" {halo}"),
                &pl,
            );
        }
    } else {
        let reason = sol
            .reason()
            .map(|r| r.describe())
            .unwrap_or("Q = 0 everywhere on the edge");
        let note = format!("no force closure: {reason}");
        let _ = write!(
            s.out,
            "<text id=\"note\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"14\" \
             font-weight=\"bold\" fill=\"#922b21\">",
            px(cx),
            px(PLOT_TOP + 10.0)
        );
        for (k, line) in wrap(&note, 58).iter().enumerate() {
            let _ = write!(
                s.out,
                "<tspan x=\"{}\" dy=\"{}\">{}</tspan>",
                px(cx),
                if k == 0 { "0" } else { "17" },
                esc(line)
            );
        }
        s.raw("</text>\n");
    }
    curve_legend(s, sol.grasp().is_some());
    s.raw("</g>\n");
}

/// The curve panel's legend; the optimum's swatch only when there is one.
pub(super) fn curve_legend(s: &mut Svg, optimum: bool) {
    s.raw("<g id=\"legend\" font-size=\"13\">\n");
    let y1 = 440.0;
    let y2 = 464.0;
    let labels = ["D1", "D2", "D3", "D0 (w1 w2 w3)", "Q(\u{3c4}4)"];
    let xs = [PLOT_LEFT - 40.0, 600.0, 680.0, 760.0, 900.0];
    for i in 0..5 {
        let x = xs[i];
        s.line(
            [x, y1 - 4.0],
            [x + 30.0, y1 - 4.0],
            &curve_style(i).replace("fill=\"none\" ", ""),
        );
        s.text(x + 36.0, y1, "", labels[i]);
    }
    let x = PLOT_LEFT - 40.0;
    let _ = writeln!(
        s.out,
        "<rect x=\"{}\" y=\"{}\" width=\"30\" height=\"12\" fill=\"#d6e6f5\" stroke=\"#9bb8d3\"/>",
        px(x),
        px(y2 - 10.0)
    );
    s.text(x + 36.0, y2, "", "R_fc");
    let x = 600.0;
    let _ = writeln!(
        s.out,
        "<rect x=\"{}\" y=\"{}\" width=\"30\" height=\"{}\" fill=\"#f5cba7\" stroke=\"#935116\"/>",
        px(x),
        px(y2 - 9.0),
        px(BAR_HEIGHT)
    );
    s.text(x + 36.0, y2, "", "R_edge");
    let x = 700.0;
    let _ = writeln!(
        s.out,
        "<rect x=\"{}\" y=\"{}\" width=\"30\" height=\"{}\" fill=\"#222222\"/>",
        px(x),
        px(y2 - 9.0),
        px(BAR_HEIGHT)
    );
    s.text(x + 36.0, y2, "", "R_edge \u{2229} R_fc");
    if optimum {
        let x = 860.0;
        let _ = writeln!(
            s.out,
            "<circle cx=\"{}\" cy=\"{}\" r=\"6\" fill=\"#ffffff\" stroke=\"#000000\" \
             stroke-width=\"2\"/>",
            px(x + 15.0),
            px(y2 - 4.5)
        );
        s.text(x + 36.0, y2, "", "optimum");
    }
    s.raw("</g>\n");
}

/// Where a finger's pieces go (pixels): the arrow from `tail` to `head` along the inward normal,
/// ending just outside the contact `p`, and the label beyond the tail.
pub(super) struct FingerGeometry {
    pub(super) p: [f64; 2],
    pub(super) head: [f64; 2],
    pub(super) tail: [f64; 2],
    pub(super) label: [f64; 2],
}

impl FingerGeometry {
    pub(super) fn new(p: [f64; 2], n: [f64; 2]) -> Self {
        let tail = add(p, n, -(DOT_R + 2.0 + ARROW_LEN));
        FingerGeometry {
            p,
            head: add(p, n, -(DOT_R + 2.0)),
            tail,
            label: add(tail, n, -12.0),
        }
    }
}

/// A finger: its force arrow, a dot (or the white circle of the optimum) and its label.
pub(super) fn finger(s: &mut Svg, g: &FingerGeometry, label: &str, id: &str, optimal: bool) {
    let _ = writeln!(s.out, "<g id=\"{id}\">");
    s.arrow(g.tail, g.head, "#000000", 2.0, "class=\"force-arrow\"");
    if optimal {
        let _ = writeln!(
            s.out,
            "<circle id=\"optimal-contact\" cx=\"{}\" cy=\"{}\" r=\"6.5\" fill=\"#ffffff\" \
             stroke=\"#000000\" stroke-width=\"2.2\"/>",
            px(g.p[0]),
            px(g.p[1])
        );
    } else {
        let _ = writeln!(
            s.out,
            "<circle class=\"finger\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"#000000\"/>",
            px(g.p[0]),
            px(g.p[1]),
            px(DOT_R)
        );
    }
    s.text(
        g.label[0],
        g.label[1] + 5.0,
        "text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\"",
        label,
    );
    s.raw("</g>\n");
}

/// Outlines with more edges than this get labels only on the edges that carry a finger.
const LABEL_ALL_MAX_EDGES: usize = 100;

pub(super) fn object_panel(s: &mut Svg, input: &PlotInput, pp: &PolygonPlot) {
    let sol = input.solution;
    let tr = object_fit(pp);
    let poly = pp.polygon;
    let n = poly.len();
    let _ = writeln!(
        s.out,
        "<g id=\"object-panel\" data-scale=\"{}\" data-ox=\"{}\" data-oy=\"{}\">",
        num(tr.scale, 6),
        num(tr.ox, 6),
        num(tr.oy, 6)
    );
    let cx = 0.5 * (OBJ_LEFT + OBJ_RIGHT);
    s.text(
        cx,
        56.0,
        "id=\"object-title\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\"",
        &format!("Object: fourth finger on edge e{}", pp.fourth.edge),
    );
    s.text(
        cx,
        74.0,
        "text-anchor=\"middle\" font-size=\"13\" fill=\"#333333\"",
        &format!(
            "fixed fingers on e{}, e{}, e{}",
            pp.contacts[0].edge, pp.contacts[1].edge, pp.contacts[2].edge
        ),
    );
    // The polygon.
    let mut pts = String::new();
    for (k, v) in poly.vertices().iter().enumerate() {
        let p = tr.map(*v);
        let _ = write!(
            pts,
            "{}{},{}",
            if k == 0 { "" } else { " " },
            px(p[0]),
            px(p[1])
        );
    }
    let _ = writeln!(
        s.out,
        "<polygon id=\"object\" points=\"{pts}\" fill=\"#e2e2e2\" stroke=\"#333333\" \
         stroke-width=\"1.5\" stroke-linejoin=\"round\"/>"
    );
    for (k, h) in pp.holes.iter().enumerate() {
        let mut pts = String::new();
        for (j, v) in h.iter().enumerate() {
            let p = tr.map(*v);
            let _ = write!(
                pts,
                "{}{},{}",
                if j == 0 { "" } else { " " },
                px(p[0]),
                px(p[1])
            );
        }
        let _ = writeln!(
            s.out,
            "<polygon id=\"hole-{k}\" points=\"{pts}\" fill=\"#ffffff\" stroke=\"#333333\" \
             stroke-width=\"1.2\" stroke-linejoin=\"round\"/>"
        );
    }
    // The fourth edge (its usable part) and the feasible segment on it.
    let e4 = pp.fourth.edge;
    let a0 = tr.map(poly.point_at(e4, pp.fourth.at_min));
    let a1 = tr.map(poly.point_at(e4, pp.fourth.at_max));
    s.line(
        a0,
        a1,
        "id=\"fourth-edge\" stroke=\"#d35400\" stroke-width=\"4\" stroke-linecap=\"butt\"",
    );
    if let Some([t0, t1]) = feasible_on_edge(sol.feasible, &pp.fourth) {
        let p0 = tr.map(poly.point_at(e4, t0));
        let p1 = tr.map(poly.point_at(e4, t1));
        let _ = writeln!(
            s.out,
            "<line id=\"feasible-segment\" data-at-min=\"{}\" data-at-max=\"{}\" x1=\"{}\" \
             y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#111111\" stroke-width=\"7\" \
             stroke-linecap=\"butt\"/>",
            num(t0, 6),
            num(t1, 6),
            px(p0[0]),
            px(p0[1]),
            px(p1[0]),
            px(p1[1])
        );
    }
    // The plateau (a flat interval of optimal τ4): every point of it on the edge is optimal.
    let plateau_drawn = match (sol.plateau(), sol.force_closure()) {
        (Some(pl), true) => {
            let (t0, t1) = (pp.fourth.at(pl.min), pp.fourth.at(pl.max));
            let p0 = tr.map(poly.point_at(e4, t0));
            let p1 = tr.map(poly.point_at(e4, t1));
            let _ = writeln!(
                s.out,
                "<line id=\"plateau-segment\" data-at-min=\"{}\" data-at-max=\"{}\" x1=\"{}\" \
                 y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#27ae60\" stroke-width=\"7\" \
                 stroke-linecap=\"round\"/>",
                num(t0.min(t1), 6),
                num(t0.max(t1), 6),
                px(p0[0]),
                px(p0[1]),
                px(p1[0]),
                px(p1[1])
            );
            true
        }
        _ => false,
    };
    // The fingers' geometry first: labels keep clear of it.
    let fixed: Vec<FingerGeometry> = pp
        .contacts
        .iter()
        .map(|ct| FingerGeometry::new(tr.map(ct.point), pdir(poly.inward_normal(ct.edge))))
        .collect();
    let optimal = sol.tau().map(|t| {
        let p = tr.map(poly.point_at(e4, pp.fourth.at(t)));
        FingerGeometry::new(p, pdir(poly.inward_normal(e4)))
    });
    let c = tr.map(pp.center);
    let mut obs = Obstacles::default();
    obs.points.push((c, 8.0));
    for g in fixed.iter().chain(optimal.as_ref()) {
        obs.points.push((g.p, DOT_R + 2.0));
        obs.points.push((g.label, 9.0));
        obs.segments.push((g.tail, g.head));
    }
    let pix: Vec<[f64; 2]> = poly.vertices().iter().map(|v| tr.map(*v)).collect();
    // Vertex labels outside, along the outward bisector or turned away from what is there.
    // On a large outline (a flattened curve) every vertex and edge cannot be labelled legibly,
    // and placing 2n labels clear of each other is quadratic: label only the edges that carry a
    // finger, and no vertices.
    let large = n > LABEL_ALL_MAX_EDGES;
    let labelled_edges: Vec<usize> = if large {
        let mut v: Vec<usize> = pp.contacts.iter().map(|ct| ct.edge).collect();
        v.push(e4);
        v.sort_unstable();
        v.dedup();
        v
    } else {
        (0..n).collect()
    };
    let labelled_vertices = if large { 0 } else { n };
    let mut vertex_pos = Vec::with_capacity(labelled_vertices);
    for i in 0..labelled_vertices {
        let prev = (i + n - 1) % n;
        let ni = poly.inward_normal(i);
        let np = poly.inward_normal(prev);
        let out = unit([-(ni[0] + np[0]), -(ni[1] + np[1])]).unwrap_or_else(|| {
            // A spike: the incoming edge's direction points outward.
            let (a, b) = poly.edge(prev);
            unit([b[0] - a[0], b[1] - a[1]]).unwrap_or([0.0, 1.0])
        });
        let cands: Vec<[f64; 2]> = [0.0, 50.0, -50.0, 100.0, -100.0]
            .iter()
            .flat_map(|&deg| [14.0, 22.0].map(|r| add(pix[i], rotate(pdir(out), deg), r)))
            .filter(|&q| !inside(&pix, q))
            .collect();
        let q = if cands.is_empty() {
            add(pix[i], pdir(out), 14.0)
        } else {
            obs.place(&cands, 14.0)
        };
        obs.points.push((q, 8.0));
        vertex_pos.push(q);
    }
    // Edge labels inside the object, at the midpoint or slid along the edge to keep clear.
    let mut edge_pos = Vec::with_capacity(labelled_edges.len());
    for &i in &labelled_edges {
        let nrm = pdir(poly.inward_normal(i));
        let cands: Vec<[f64; 2]> = [0.5, 0.35, 0.65, 0.2, 0.8]
            .iter()
            .map(|&at| add(tr.map(poly.point_at(i, at)), nrm, 16.0))
            .collect();
        let q = obs.place(&cands, 14.0);
        obs.points.push((q, 8.0));
        edge_pos.push((i, q));
    }
    s.raw("<g id=\"edge-labels\" font-size=\"13\" fill=\"#555555\" text-anchor=\"middle\">\n");
    for (i, q) in &edge_pos {
        s.text(q[0], q[1] + 4.5, "", &format!("e{i}"));
    }
    s.raw("</g>\n");
    s.raw("<g id=\"vertex-labels\" font-size=\"13\" fill=\"#1a5276\" text-anchor=\"middle\">\n");
    for (i, q) in vertex_pos.iter().enumerate() {
        s.text(q[0], q[1] + 4.5, "", &format!("v{i}"));
    }
    s.raw("</g>\n");
    // Centre of mass.
    let _ = writeln!(
        s.out,
        "<path id=\"center-of-mass\" d=\"M{} {} L{} {} M{} {} L{} {}\" stroke=\"#000000\" \
         stroke-width=\"2\"/>",
        px(c[0] - 7.0),
        px(c[1] - 7.0),
        px(c[0] + 7.0),
        px(c[1] + 7.0),
        px(c[0] - 7.0),
        px(c[1] + 7.0),
        px(c[0] + 7.0),
        px(c[1] - 7.0)
    );
    // The fingers.
    for (k, g) in fixed.iter().enumerate() {
        finger(
            s,
            g,
            &format!("f{}", k + 1),
            &format!("finger-{}", k + 1),
            false,
        );
    }
    if let Some(g) = &optimal {
        finger(s, g, "f4", "finger-4", true);
    }
    // The legend lists what is drawn: no "optimal f4" without an optimum, "plateau" with one.
    const FEASIBLE: &str = "stroke=\"#111111\" stroke-width=\"7\"";
    const PLATEAU: &str = "stroke=\"#27ae60\" stroke-width=\"7\"";
    const EDGE: &str = "stroke=\"#d35400\" stroke-width=\"4\"";
    let mut kinds: Vec<(Swatch, &str)> = vec![(Swatch::Dot(0.0), "f1\u{2013}f3")];
    if optimal.is_some() {
        kinds.push((Swatch::Ring(0.0), "optimal f4"));
    }
    if sol.feasible.is_some() {
        kinds.push((Swatch::Line(0.0, 0.0, FEASIBLE), "feasible"));
    }
    if plateau_drawn {
        kinds.push((Swatch::Line(0.0, 0.0, PLATEAU), "plateau"));
    }
    kinds.push((Swatch::Line(0.0, 0.0, EDGE), "edge"));
    kinds.push((Swatch::Cross(0.0), "CoM"));
    legend(s, "object-legend", &lay_out_legend(&kinds));
    s.raw("</g>\n");
}

pub(super) fn force_panel(s: &mut Svg, input: &PlotInput) {
    let sol = input.solution;
    let problem = input.problem;
    let cx = 0.5 * (OBJ_LEFT + OBJ_RIGHT);
    let cy = 0.5 * (OBJ_TOP + OBJ_BOTTOM) + 4.0;
    let r = 140.0;
    let _ = writeln!(
        s.out,
        "<g id=\"force-panel\" data-cx=\"{}\" data-cy=\"{}\" data-r=\"{}\">",
        px(cx),
        px(cy),
        px(r)
    );
    s.text(
        cx,
        56.0,
        "id=\"force-title\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\"",
        "Force space: P_f and its bounds",
    );
    let mut sub = match sol.force.q_f_pair {
        Some(pq) => format!(
            "Q_f = {} (f{} f{})",
            num(sol.force.q_f, 4),
            pq[0] + 1,
            pq[1] + 1
        ),
        None => "the forces do not positively span the plane".to_string(),
    };
    if let Some(cl) = sol.class {
        let _ = write!(
            sub,
            ", C{}{} = {}",
            cl.pair[0] + 1,
            cl.pair[1] + 1,
            num(cl.c_ij, 4)
        );
    }
    s.text(
        cx,
        74.0,
        "text-anchor=\"middle\" font-size=\"13\" fill=\"#333333\"",
        &sub,
    );
    let map = |f: [f64; 2], k: f64| [cx + r * k * f[0], cy - r * k * f[1]];
    // Axes and unit circle.
    s.line(
        [cx - r - 20.0, cy],
        [cx + r + 20.0, cy],
        "stroke=\"#cccccc\" stroke-width=\"1\"",
    );
    s.line(
        [cx, cy - r - 20.0],
        [cx, cy + r + 20.0],
        "stroke=\"#cccccc\" stroke-width=\"1\"",
    );
    let _ = writeln!(
        s.out,
        "<circle id=\"unit-circle\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"none\" stroke=\"#888888\" \
         stroke-width=\"1\"/>",
        px(cx),
        px(cy),
        px(r)
    );
    let alphas = [
        problem.fixed[0].alpha,
        problem.fixed[1].alpha,
        problem.fixed[2].alpha,
        problem.alpha,
    ];
    let dir = |a: f64| [a.cos(), a.sin()];
    // P_f: the tips in angular order (points on a circle: the polygon is convex).
    let mut pts = String::new();
    for (k, &i) in sol.force.order.iter().enumerate() {
        let p = map(dir(alphas[i]), 1.0);
        let _ = write!(
            pts,
            "{}{},{}",
            if k == 0 { "" } else { " " },
            px(p[0]),
            px(p[1])
        );
    }
    let _ = writeln!(
        s.out,
        "<polygon id=\"force-polygon\" points=\"{pts}\" fill=\"#e2e2e2\" fill-opacity=\"0.8\" \
         stroke=\"#333333\" stroke-width=\"1.5\" stroke-linejoin=\"round\"/>"
    );
    // Q_f circle.
    if sol.force.q_f > 0.0 {
        let _ = writeln!(
            s.out,
            "<circle id=\"qf-circle\" data-q-f=\"{}\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"none\" \
             stroke=\"#000000\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>",
            num(sol.force.q_f, 6),
            px(cx),
            px(cy),
            px(r * sol.force.q_f)
        );
    }
    // The internal bound C_ij.
    if let Some(cl) = sol.class {
        let (i, j) = (cl.pair[0], cl.pair[1]);
        let (pi, pj) = (map(dir(alphas[i]), 1.0), map(dir(alphas[j]), 1.0));
        s.line(
            pi,
            pj,
            "id=\"internal-bound\" stroke=\"#c0392b\" stroke-width=\"2.5\" \
             stroke-dasharray=\"10 4 2 4\"",
        );
    }
    // Forces.
    for (k, &a) in alphas.iter().enumerate() {
        let tip = map(dir(a), 1.0);
        s.arrow(
            [cx, cy],
            tip,
            if k == 3 { "#000000" } else { "#333333" },
            if k == 3 { 2.5 } else { 1.8 },
            &format!("id=\"force-{}\"", k + 1),
        );
        let lp = map(dir(a), 1.0 + 22.0 / r);
        s.text(
            lp[0],
            lp[1] + 5.0,
            "text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\"",
            &format!("f{}", k + 1),
        );
    }
    legend(
        s,
        "force-legend",
        &[
            (
                Swatch::Line(
                    30.0,
                    60.0,
                    "stroke=\"#000000\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"",
                ),
                66.0,
                "radius Q_f",
            ),
            (
                Swatch::Line(
                    160.0,
                    190.0,
                    "stroke=\"#c0392b\" stroke-width=\"2.5\" stroke-dasharray=\"10 4 2 4\"",
                ),
                196.0,
                "internal bound C_ij",
            ),
            (Swatch::Rect(340.0), 370.0, "P_f"),
        ],
    );
    s.raw("</g>\n");
}

/// A legend swatch, drawn left of its label (x in whole pixels, printed as integers).
enum Swatch {
    /// A filled dot at x (a fixed finger).
    Dot(f64),
    /// An open ring at x (the optimal f4).
    Ring(f64),
    /// A line from x1 to x2 with the given stroke attributes.
    Line(f64, f64, &'static str),
    /// A cross at x (the centre of mass).
    Cross(f64),
    /// A small grey rectangle at x (a polygon).
    Rect(f64),
}

/// Whether the segment `a`–`b` meets the rectangle `[x0, y0, x1, y1]` (Liang–Barsky).
fn segment_meets_rect(a: [f64; 2], b: [f64; 2], r: [f64; 4]) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d[0], a[0] - r[0]),
        (d[0], r[2] - a[0]),
        (-d[1], a[1] - r[1]),
        (d[1], r[3] - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// The legend items placed left to right from x = 20 (whole pixels): each swatch, then its
/// label, then a gap; the swatches' own x in `kinds` are ignored.
fn lay_out_legend<'a>(kinds: &[(Swatch, &'a str)]) -> Vec<(Swatch, f64, &'a str)> {
    let mut x: f64 = 20.0;
    let mut out = Vec::with_capacity(kinds.len());
    for (kind, label) in kinds {
        let (swatch, w) = match *kind {
            Swatch::Dot(_) => (Swatch::Dot(x + 6.0), 16.0),
            Swatch::Ring(_) => (Swatch::Ring(x + 6.0), 16.0),
            Swatch::Line(_, _, st) => (Swatch::Line(x, x + 22.0, st), 28.0),
            Swatch::Cross(_) => (Swatch::Cross(x + 5.0), 16.0),
            Swatch::Rect(_) => (Swatch::Rect(x), 30.0),
        };
        out.push((swatch, x + w, *label));
        x = (x + w + text_width(label, 13.0, false) + 6.0).round();
    }
    out
}

/// The legend row under a panel: each swatch, then its label at `text_x`.
fn legend(s: &mut Svg, id: &str, items: &[(Swatch, f64, &str)]) {
    let y = 468.0;
    let _ = writeln!(s.out, "<g id=\"{id}\" font-size=\"13\">");
    for (swatch, text_x, label) in items {
        match *swatch {
            Swatch::Dot(x) => {
                let _ = writeln!(
                    s.out,
                    "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"#000000\"/>",
                    x,
                    px(y - 4.5),
                    px(DOT_R)
                );
            }
            Swatch::Ring(x) => {
                let _ = writeln!(
                    s.out,
                    "<circle cx=\"{}\" cy=\"{}\" r=\"6\" fill=\"#ffffff\" stroke=\"#000000\" \
                     stroke-width=\"2\"/>",
                    x,
                    px(y - 4.5)
                );
            }
            Swatch::Line(x1, x2, style) => s.line([x1, y - 4.5], [x2, y - 4.5], style),
            Swatch::Cross(x) => {
                let (a, b) = (x - 5.0, x + 5.0);
                let _ = writeln!(
                    s.out,
                    "<path d=\"M{a} {} L{b} {} M{a} {} L{b} {}\" stroke=\"#000000\" \
                     stroke-width=\"2\"/>",
                    px(y - 9.5),
                    px(y + 0.5),
                    px(y + 0.5),
                    px(y - 9.5)
                );
            }
            Swatch::Rect(x) => {
                let _ = writeln!(
                    s.out,
                    "<rect x=\"{}\" y=\"{}\" width=\"24\" height=\"12\" fill=\"#e2e2e2\" \
                     stroke=\"#333333\"/>",
                    x,
                    px(y - 10.0)
                );
            }
        }
        s.text(*text_x, y, "", label);
    }
    s.raw("</g>\n");
}

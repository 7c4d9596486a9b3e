//! The last step of every figure: typesetting of the notation in its SVG text, then the PNG
//! rasterized from that same SVG by resvg with the embedded font, so the SVG and the PNG are
//! one picture (plotters' own bitmap text is badly kerned and sets the decimal point high).

use std::sync::{Arc, OnceLock};

/// Notation written `base_sub` in labels, drawn with `sub` as a subscript. Longer subscripts
/// of the same base come first, so `f_mid` is never read as `f_m` followed by `id`.
const SUBSCRIPTS: [(&str, &str); 10] = [
    ("f", "min"),
    ("f", "max"),
    ("f", "mid"),
    ("f", "m"),
    ("f", "p"),
    ("W", "S"),
    ("‖", "∞"),
    ("‖", "1"),
    ("‖", "2"),
    ("‖", "p"),
];

/// Subscript size relative to the text, and how far its baseline drops (in the text's size).
const SUB_SCALE: f64 = 0.72;
const SUB_DROP: f64 = 0.28;

/// Rewrites the content of every `<text>` element of a plotters SVG so the notation of
/// [`SUBSCRIPTS`] is set as subscripts (`<tspan>` with a baseline shift by `dy`, which browsers
/// and resvg both honour), and leaves everything else byte for byte.
pub(crate) fn typeset(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(open) = rest.find("<text") {
        let Some(tag_end) = rest[open..].find('>').map(|i| open + i + 1) else {
            break;
        };
        let Some(close) = rest[tag_end..].find("</text>").map(|i| tag_end + i) else {
            break;
        };
        let tag = &rest[open..tag_end];
        out.push_str(&rest[..tag_end]);
        let size = attribute(tag, "font-size")
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(12.0);
        out.push_str(&subscripts(&rest[tag_end..close], size));
        rest = &rest[close..];
    }
    out.push_str(rest);
    out
}

/// The value of `name="…"` in a tag.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// One SVG text node's content with its notation set as subscripts.
fn subscripts(text: &str, size: f64) -> String {
    let drop = SUB_DROP * size;
    let small = SUB_SCALE * size;
    set_notation(text, |base, sub| {
        format!(
            "{base}<tspan dy=\"{drop:.2}\" font-size=\"{small:.2}\">{sub}</tspan><tspan dy=\"-{drop:.2}\"></tspan>"
        )
    })
}

/// Text for HTML or GitHub Markdown with the notation set as `<sub>` subscripts, except inside
/// backtick code spans (identifiers such as `f_mid`-named columns stay as written).
pub(crate) fn html_subscripts(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for (i, part) in text.split('`').enumerate() {
        if i > 0 {
            out.push('`');
        }
        if i % 2 == 1 {
            out.push_str(part);
        } else {
            out.push_str(&set_notation(part, |base, sub| {
                format!("{base}<sub>{sub}</sub>")
            }));
        }
    }
    out
}

/// `text` with every standalone occurrence of the notation of [`SUBSCRIPTS`] replaced by
/// `render(base, sub)`.
fn set_notation(text: &str, render: impl Fn(&str, &str) -> String) -> String {
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    'scan: while i < text.len() {
        for (base, sub) in SUBSCRIPTS {
            let pattern_len = base.len() + 1 + sub.len();
            let Some(candidate) = text.get(i..i + pattern_len) else {
                continue;
            };
            let standalone_end = text[i + pattern_len..]
                .chars()
                .next()
                .is_none_or(|c| !c.is_alphanumeric());
            // A letter base must start a word (`f_min`, not `my_f_min`); a symbol base
            // (`‖_∞`) follows whatever it closes.
            let standalone_start = !base.starts_with(char::is_alphanumeric)
                || text[..i]
                    .chars()
                    .next_back()
                    .is_none_or(|c| !c.is_alphanumeric());
            if candidate.starts_with(base)
                && candidate[base.len()..].starts_with('_')
                && candidate.ends_with(sub)
                && standalone_start
                && standalone_end
            {
                out.push_str(&render(base, sub));
                i += pattern_len;
                continue 'scan;
            }
        }
        let c = text[i..].chars().next().expect("i is a char boundary");
        out.push(c);
        i += c.len_utf8();
    }
    out
}

/// The font database of the rasterizer: the embedded font only, so a PNG is the same on every
/// machine whatever fonts it has.
fn options() -> &'static resvg::usvg::Options<'static> {
    static OPTIONS: OnceLock<resvg::usvg::Options<'static>> = OnceLock::new();
    OPTIONS.get_or_init(|| {
        let mut fonts = resvg::usvg::fontdb::Database::new();
        fonts.load_font_data(crate::charts::FONT_BYTES.to_vec());
        let family = fonts
            .faces()
            .next()
            .and_then(|f| f.families.first().map(|(name, _)| name.clone()))
            .unwrap_or_else(|| "DejaVu Sans".into());
        fonts.set_sans_serif_family(family.clone());
        resvg::usvg::Options {
            font_family: family,
            fontdb: Arc::new(fonts),
            ..Default::default()
        }
    })
}

/// The PNG of an SVG document, at the SVG's own size in pixels.
pub(crate) fn png(svg: &str) -> Result<Vec<u8>, String> {
    let tree = resvg::usvg::Tree::from_str(svg, options()).map_err(|e| e.to_string())?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("a figure of {}×{} pixels", size.width(), size.height()))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notation_becomes_subscripts_and_nothing_else_changes() {
        let svg = "<svg><text x=\"1\" font-size=\"10\">\nf ≥ f_min, ‖f − f_mid‖_∞, my_robot, f_mix\n</text><rect/></svg>";
        let out = typeset(svg);
        assert!(out.contains("f<tspan dy=\"2.80\" font-size=\"7.20\">min</tspan>"));
        assert!(out.contains("f<tspan dy=\"2.80\" font-size=\"7.20\">mid</tspan>"));
        assert!(out.contains("‖<tspan dy=\"2.80\" font-size=\"7.20\">∞</tspan>"));
        // Not notation: a word with an underscore, and a longer word starting like one.
        assert!(out.contains("my_robot, f_mix"));
        assert!(out.ends_with("</text><rect/></svg>"));
        assert_eq!(typeset("<svg><rect/></svg>"), "<svg><rect/></svg>");
    }

    #[test]
    fn html_notation_uses_sub_outside_code_spans() {
        assert_eq!(
            html_subscripts("inside W_S, relative to f_mid; `f_mid` and `pnorm-p2-none-mid`"),
            "inside W<sub>S</sub>, relative to f<sub>mid</sub>; `f_mid` and `pnorm-p2-none-mid`"
        );
    }

    #[test]
    fn png_has_the_svg_size() {
        let svg = "<svg width=\"40\" height=\"30\" xmlns=\"http://www.w3.org/2000/svg\"><text x=\"2\" y=\"20\" font-family=\"sans-serif\" font-size=\"12\">f_min</text></svg>";
        let bytes = png(&typeset(svg)).expect("renders");
        // PNG signature, then the IHDR chunk's width and height (big-endian).
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((width, height), (40, 30));
    }
}

//! The report as a document: blocks (headings, paragraphs, tables, figures) built once and written
//! as Markdown and as self-contained HTML, and the figure files.

use crate::raster;
use crate::ReportError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub(super) enum Block {
    Heading(u8, String),
    Para(String),
    Table {
        header: Vec<String>,
        rows: Vec<Vec<String>>,
    },
    Figure {
        caption: String,
        svg: String,
        png: String,
        svg_file: String,
    },
}

/// The document under construction and the files written so far.
pub(crate) struct Doc {
    pub(super) out_dir: PathBuf,
    pub(super) blocks: Vec<Block>,
    pub(super) files: Vec<String>,
}

impl Doc {
    pub(crate) fn heading(&mut self, level: u8, text: impl Into<String>) {
        self.blocks.push(Block::Heading(level, text.into()));
    }

    pub(crate) fn para(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Para(text.into()));
    }

    pub(crate) fn table(&mut self, header: Vec<String>, rows: Vec<Vec<String>>) {
        self.blocks.push(Block::Table { header, rows });
    }

    fn png_path(&self, stem: &str) -> PathBuf {
        self.out_dir.join(format!("{stem}.png"))
    }

    pub(crate) fn figure(
        &mut self,
        stem: &str,
        svg: Result<String, String>,
        caption: String,
    ) -> Result<(), ReportError> {
        let svg = svg.map_err(|message| ReportError::Write {
            path: self.png_path(stem),
            message,
        })?;
        add_figure(
            &self.out_dir,
            stem,
            svg,
            caption,
            &mut self.blocks,
            &mut self.files,
        )
    }
}

pub(super) fn markdown(blocks: &[Block]) -> String {
    // GitHub renders `<sub>`: the notation is set as subscripts outside code spans.
    let sub = raster::html_subscripts;
    let mut out = String::new();
    for b in blocks {
        match b {
            Block::Heading(level, text) => {
                let _ = writeln!(out, "{} {}\n", "#".repeat(*level as usize), sub(text));
            }
            Block::Para(text) => {
                let _ = writeln!(out, "{}\n", sub(text));
            }
            Block::Table { header, rows } => {
                let cells = |r: &[String]| r.iter().map(|c| sub(c)).collect::<Vec<_>>().join(" | ");
                let _ = writeln!(out, "| {} |", cells(header));
                let _ = writeln!(
                    out,
                    "|{}|",
                    header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
                );
                for r in rows {
                    let _ = writeln!(out, "| {} |", cells(r));
                }
                out.push('\n');
            }
            Block::Figure { caption, png, .. } => {
                // Alt text is plain: the notation stays as written there.
                let _ = writeln!(out, "![{caption}]({png})\n\n*{}*\n", sub(caption));
            }
        }
    }
    out
}

pub(super) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Inline code spans in backticks become `<code>`; outside them the notation is set as
/// subscripts.
pub(super) fn inline(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in escape(s).split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<code>{part}</code>");
        } else {
            out.push_str(&raster::html_subscripts(part));
        }
    }
    out
}

pub(super) fn html(name: &str, blocks: &[Block]) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cablebench report: {}</title>\n<style>body{{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;color:#222}}table{{border-collapse:collapse;margin:1em 0;font-size:13px}}td,th{{border:1px solid #bbb;padding:3px 7px;text-align:right}}td:first-child,th:first-child{{text-align:left}}figure{{margin:1.5em 0}}figcaption{{font-style:italic;color:#444}}code{{background:#f3f3f3;padding:0 3px}}svg{{max-width:100%;height:auto}}</style></head><body>\n",
        escape(name)
    );
    for b in blocks {
        match b {
            Block::Heading(level, text) => {
                let _ = writeln!(out, "<h{level}>{}</h{level}>", inline(text));
            }
            Block::Para(text) => {
                let _ = writeln!(out, "<p>{}</p>", inline(text));
            }
            Block::Table { header, rows } => {
                out.push_str("<table><thead><tr>");
                for h in header {
                    let _ = write!(out, "<th>{}</th>", inline(h));
                }
                out.push_str("</tr></thead><tbody>\n");
                for r in rows {
                    out.push_str("<tr>");
                    for c in r {
                        let _ = write!(out, "<td>{}</td>", inline(c));
                    }
                    out.push_str("</tr>\n");
                }
                out.push_str("</tbody></table>\n");
            }
            Block::Figure {
                caption,
                svg,
                svg_file,
                ..
            } => {
                let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
                let _ = writeln!(
                    out,
                    "<figure id=\"{}\">{body}<figcaption>{}</figcaption></figure>",
                    escape(svg_file),
                    inline(caption)
                );
            }
        }
    }
    out.push_str("</body></html>\n");
    out
}

/// Typesets a rendered chart and saves it as `<stem>.svg` and, rasterized from that same SVG,
/// as `<stem>.png`; returns the typeset SVG.
pub(crate) fn save_figure(out_dir: &Path, stem: &str, svg: &str) -> Result<String, ReportError> {
    let svg = raster::typeset(svg);
    let path = out_dir.join(format!("{stem}.svg"));
    std::fs::write(&path, &svg).map_err(|e| ReportError::Write {
        path: path.clone(),
        message: e.to_string(),
    })?;
    let png_path = out_dir.join(format!("{stem}.png"));
    let png = raster::png(&svg).map_err(|message| ReportError::Write {
        path: png_path.clone(),
        message,
    })?;
    std::fs::write(&png_path, png).map_err(|e| ReportError::Write {
        path: png_path.clone(),
        message: e.to_string(),
    })?;
    Ok(svg)
}

/// Saves a rendered chart ([`save_figure`]) and adds it to the document.
pub(super) fn add_figure(
    out_dir: &Path,
    stem: &str,
    svg: String,
    caption: String,
    blocks: &mut Vec<Block>,
    files: &mut Vec<String>,
) -> Result<(), ReportError> {
    let svg = save_figure(out_dir, stem, &svg)?;
    files.push(format!("{stem}.svg"));
    files.push(format!("{stem}.png"));
    blocks.push(Block::Figure {
        caption,
        svg,
        png: format!("{stem}.png"),
        svg_file: format!("{stem}.svg"),
    });
    Ok(())
}

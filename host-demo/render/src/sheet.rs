//! Labelled contact sheets (the paper's side-by-side figures) and captions, drawn with
//! embedded-graphics' monospaced fonts.
//!
//! The fonts are the ISO 8859-7 (Latin/Greek) variants: ASCII plus Greek letters, so captions
//! can say "β = 2.0" or "τ" as the paper does; characters outside the set draw as '?'.

use embedded_graphics::mono_font::MonoTextStyleBuilder;
use embedded_graphics::mono_font::iso_8859_7::{FONT_6X10, FONT_10X20};
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::*;
use embedded_graphics::primitives::Rectangle;
use embedded_graphics::text::{Baseline, Text};

use super::error::RenderError;
use super::png_target::PngTarget;

/// Space around and between tiles, pixels.
const MARGIN: u32 = 8;
/// Gap between a tile and its caption, pixels.
const CAPTION_GAP: u32 = 4;
const SHEET_BACKGROUND: Rgb888 = Rgb888::new(246, 245, 240);
const INK: Rgb888 = Rgb888::new(24, 24, 28);

/// Draw `text` in the 6 × 10 font, dark on a pale box, with its top-left corner at `at`;
/// `\n` starts a new line. Legible over any image.
pub fn caption<D>(target: &mut D, text: &str, at: Point) -> Result<(), D::Error>
where
    D: DrawTarget<Color = Rgb888>,
{
    let style = MonoTextStyleBuilder::new()
        .font(&FONT_6X10)
        .text_color(INK)
        .background_color(SHEET_BACKGROUND)
        .build();
    Text::with_baseline(text, at, style, Baseline::Top).draw(target)?;
    Ok(())
}

/// Lay `tiles` out in a grid of `columns` columns (fewer if there are fewer tiles), each cell
/// as large as the largest tile, with its caption word-wrapped beneath it and `title` (in the
/// 10 × 20 font, wrapped) across the top.
///
/// Errors: no tiles, 0 columns, or a sheet that would exceed 8192 pixels a side.
pub fn contact_sheet(
    tiles: &[(String, PngTarget)],
    columns: usize,
    title: &str,
) -> Result<PngTarget, RenderError> {
    if tiles.is_empty() {
        return Err(RenderError::NoTiles);
    }
    if columns == 0 {
        return Err(RenderError::ZeroColumns);
    }
    let columns = columns.min(tiles.len());
    let rows = tiles.len().div_ceil(columns);
    let cell_width = tiles.iter().map(|(_, tile)| tile.width()).max().unwrap_or(1);
    let cell_height = tiles.iter().map(|(_, tile)| tile.height()).max().unwrap_or(1);

    let caption_font = &FONT_6X10;
    let title_font = &FONT_10X20;
    let captions: Vec<Vec<String>> = tiles
        .iter()
        .map(|(text, _)| wrap(text, chars_per_line(cell_width, caption_font.character_size.width)))
        .collect();
    let caption_lines = captions.iter().map(Vec::len).max().unwrap_or(0);
    let caption_height = lines_height(caption_lines, caption_font.character_size.height);

    let sheet_width = u64::from(MARGIN) + columns as u64 * (u64::from(cell_width) + u64::from(MARGIN));
    let title_lines = wrap(
        title,
        chars_per_line(
            sheet_width.saturating_sub(2 * u64::from(MARGIN)).min(u64::from(u32::MAX)) as u32,
            title_font.character_size.width,
        ),
    );
    let title_height = lines_height(title_lines.len(), title_font.character_size.height);
    let row_height =
        u64::from(cell_height) + u64::from(CAPTION_GAP) + u64::from(caption_height) + u64::from(MARGIN);
    let sheet_height = u64::from(MARGIN) + u64::from(title_height) + rows as u64 * row_height;
    let to_side = |side: u64| u32::try_from(side).unwrap_or(u32::MAX);
    let mut sheet = PngTarget::new(to_side(sheet_width), to_side(sheet_height))?;

    // PngTarget draws infallibly, so the `Infallible` results below cannot be errors.
    let Ok(()) = sheet.clear(SHEET_BACKGROUND);
    let title_style = MonoTextStyleBuilder::new().font(title_font).text_color(INK).build();
    let caption_style = MonoTextStyleBuilder::new().font(caption_font).text_color(INK).build();
    let Ok(_) = Text::with_baseline(
        &title_lines.join("\n"),
        Point::new(MARGIN as i32, MARGIN as i32),
        title_style,
        Baseline::Top,
    )
    .draw(&mut sheet);

    let title_bottom = MARGIN + title_height;
    for (index, ((_, tile), lines)) in tiles.iter().zip(&captions).enumerate() {
        // Sheet sides are ≤ 8192 here, so every coordinate fits an i32.
        let cell_x = MARGIN + (index % columns) as u32 * (cell_width + MARGIN);
        let cell_y = title_bottom + (index / columns) as u32 * row_height as u32;
        let tile_area =
            Rectangle::new(Point::new(cell_x as i32, cell_y as i32), Size::new(tile.width(), tile.height()));
        let Ok(()) = sheet.fill_contiguous(&tile_area, tile.colors());
        let caption_at = Point::new(cell_x as i32, (cell_y + cell_height + CAPTION_GAP) as i32);
        let Ok(_) =
            Text::with_baseline(&lines.join("\n"), caption_at, caption_style, Baseline::Top).draw(&mut sheet);
    }
    Ok(sheet)
}

/// How many characters of `char_width` pixels fit in `width` pixels (at least one).
fn chars_per_line(width: u32, char_width: u32) -> usize {
    (width / char_width.max(1)).max(1) as usize
}

/// Height of `lines` lines of a font `line_height` pixels tall, plus one pixel of leading each,
/// or 0 for no lines.
fn lines_height(lines: usize, line_height: u32) -> u32 {
    u32::try_from(lines).unwrap_or(u32::MAX).saturating_mul(line_height + 1)
}

/// Greedy word wrap to at most `width` characters per line; explicit `\n` breaks are kept and
/// a word longer than a line is split. Empty text gives no lines.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    for paragraph in text.lines() {
        let mut line = String::new();
        for word in paragraph.split_whitespace() {
            let mut word: Vec<char> = word.chars().collect();
            while word.len() > width {
                if !line.is_empty() {
                    lines.push(std::mem::take(&mut line));
                }
                lines.push(word.drain(..width).collect());
            }
            let word: String = word.into_iter().collect();
            let needed = line.chars().count() + usize::from(!line.is_empty()) + word.chars().count();
            if needed > width && !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(&word);
        }
        if !line.is_empty() {
            lines.push(line);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greek_letters_are_drawn_not_replaced() {
        let draw = |text: &str| {
            let mut image = PngTarget::new(8, 12).unwrap();
            let Ok(()) = caption(&mut image, text, Point::zero());
            image
        };
        assert_ne!(draw("β"), draw("?"));
        assert_ne!(draw("τ"), draw("?"));
        assert_eq!(draw("≤"), draw("?"), "outside ISO 8859-7, so the test above can fail");
    }

    #[test]
    fn wrap_breaks_on_words_and_splits_long_ones() {
        assert_eq!(wrap("HPF F = 0.3", 6), ["HPF F", "= 0.3"]);
        assert_eq!(wrap("abcdefgh", 3), ["abc", "def", "gh"]);
        assert_eq!(wrap("a\nb", 10), ["a", "b"]);
        assert!(wrap("", 10).is_empty());
    }
}

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::RgbImage;

/// Records frames into an animated GIF (looping), written to a temporary file and renamed
/// into place by [`GifRecorder::finish`], so an interrupted recording leaves no broken file.
pub struct GifRecorder {
    encoder: Option<gif::Encoder<BufWriter<File>>>,
    tmp: PathBuf,
    path: PathBuf,
    delay_cs: u16,
    size: (usize, usize),
    frames: usize,
}

impl std::fmt::Debug for GifRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GifRecorder")
            .field("path", &self.path)
            .field("frames", &self.frames)
            .finish()
    }
}

impl GifRecorder {
    /// Start a recording of `width × height` frames at `fps`.
    pub fn create(
        path: &Path,
        width: usize,
        height: usize,
        fps: f64,
    ) -> std::io::Result<GifRecorder> {
        let tmp = path.with_extension("gif.tmp");
        let file = BufWriter::new(File::create(&tmp)?);
        let mut encoder = gif::Encoder::new(file, width as u16, height as u16, &[])
            .map_err(std::io::Error::other)?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(std::io::Error::other)?;
        Ok(GifRecorder {
            encoder: Some(encoder),
            tmp,
            path: path.to_owned(),
            delay_cs: (100.0 / fps.max(1.0)).round().clamp(2.0, 500.0) as u16,
            size: (width, height),
            frames: 0,
        })
    }

    /// Append a frame (it must have the recording's size).
    pub fn push(&mut self, img: &RgbImage) -> std::io::Result<()> {
        if (img.width, img.height) != self.size {
            return Err(std::io::Error::other(format!(
                "frame is {}x{}, the recording is {}x{}",
                img.width, img.height, self.size.0, self.size.1
            )));
        }
        let Some(enc) = self.encoder.as_mut() else {
            return Err(std::io::Error::other("recording already finished"));
        };
        let mut frame =
            gif::Frame::from_rgb_speed(img.width as u16, img.height as u16, &img.data, 10);
        frame.delay = self.delay_cs;
        enc.write_frame(&frame).map_err(std::io::Error::other)?;
        self.frames += 1;
        Ok(())
    }

    /// Frames recorded so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Close the file and move it into place.
    pub fn finish(mut self) -> std::io::Result<PathBuf> {
        if let Some(enc) = self.encoder.take() {
            let mut w = enc.into_inner().map_err(std::io::Error::other)?;
            std::io::Write::flush(&mut w)?;
        }
        std::fs::rename(&self.tmp, &self.path)?;
        Ok(self.path.clone())
    }
}

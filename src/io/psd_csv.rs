//! The `--psd-csv` table: raw and Wb-weighted acceleration PSDs per position, one row per
//! frequency.

use std::io::Write;

use crate::error::Result;
use crate::io::atomic::AtomicFile;
use crate::io::format::push_f64;
use crate::sim::trace::PositionSpectrum;

/// Writes `frequency_hz,<pos>_psd_m2_s4_hz,<pos>_psd_wb_m2_s4_hz,…` to `file` and commits it.
/// All positions share the first position's frequency grid.
pub fn write_psd_csv(mut file: AtomicFile, spectra: &[PositionSpectrum]) -> Result<()> {
    let mut s = String::from("frequency_hz");
    for p in spectra {
        s.push_str(&format!(
            ",{0}_psd_m2_s4_hz,{0}_psd_wb_m2_s4_hz",
            p.position
        ));
    }
    s.push('\n');
    let n = spectra.first().map_or(0, |p| p.frequency_hz.len());
    for i in 0..n {
        push_f64(&mut s, spectra[0].frequency_hz[i]);
        for p in spectra {
            s.push(',');
            push_f64(&mut s, p.psd.get(i).copied().unwrap_or(f64::NAN));
            s.push(',');
            push_f64(&mut s, p.psd_wb.get(i).copied().unwrap_or(f64::NAN));
        }
        s.push('\n');
    }
    file.write_all(s.as_bytes())
        .map_err(|e| crate::Error::write(file.path(), e))?;
    file.commit()
}

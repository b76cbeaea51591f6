//! A map file by its extension: the one place that tells a ROS map YAML from a MovingAI
//! grid (scenario files, the CLI's `--map`, bench panels all come through here).

use std::path::Path;

use super::{MapError, MapLimits, OccupancyGrid, load_movingai_with, load_ros_map_with};
use crate::text::one_line;

/// The grid map formats a file name can stand for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapFormat {
    /// A ROS map_server YAML (`.yaml`, `.yml`) with its image; it carries its resolution.
    Ros,
    /// A MovingAI grid (`.map`); its resolution is the caller's.
    MovingAi,
}

impl MapFormat {
    /// The format of `path` by its extension (in any case), or `None` for another extension.
    pub fn of(path: &Path) -> Option<MapFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "yaml" | "yml" => Some(MapFormat::Ros),
            "map" => Some(MapFormat::MovingAi),
            _ => None,
        }
    }
}

/// Loads the grid map at `path` by its extension ([`MapFormat::of`]), refusing maps beyond
/// `limits`: a ROS map YAML, which carries its own resolution (`resolution_m` must be
/// `None`), or a MovingAI grid at `resolution_m` metres per cell (required, finite and
/// positive). The resolution is checked before the file is read.
///
/// Errors: [`MapError::UnknownFormat`], [`MapError::ResolutionGiven`],
/// [`MapError::ResolutionMissing`], [`MapError::BadResolution`], and the loaders' own.
pub fn load_map_file(
    path: &Path,
    resolution_m: Option<f64>,
    limits: &MapLimits,
) -> Result<OccupancyGrid, MapError> {
    let file = || one_line(&path.display().to_string());
    match (MapFormat::of(path), resolution_m) {
        (None, _) => Err(MapError::UnknownFormat { file: file() }),
        (Some(MapFormat::Ros), Some(r)) => Err(MapError::ResolutionGiven {
            file: file(),
            resolution_m: r,
        }),
        (Some(MapFormat::Ros), None) => Ok(load_ros_map_with(path, limits)?.0),
        (Some(MapFormat::MovingAi), None) => Err(MapError::ResolutionMissing { file: file() }),
        (Some(MapFormat::MovingAi), Some(r)) if !(r.is_finite() && r > 0.0) => {
            Err(MapError::BadResolution {
                file: file(),
                resolution_m: r,
            })
        }
        (Some(MapFormat::MovingAi), Some(r)) => load_movingai_with(path, r, limits),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn movingai(dir: &Path) -> std::path::PathBuf {
        let p = dir.join("g.MAP");
        std::fs::write(&p, "type octile\nheight 1\nwidth 2\nmap\n.@\n").expect("write");
        p
    }

    #[test]
    fn format_by_extension_in_any_case() {
        assert_eq!(MapFormat::of(Path::new("a.yaml")), Some(MapFormat::Ros));
        assert_eq!(MapFormat::of(Path::new("a.YML")), Some(MapFormat::Ros));
        assert_eq!(MapFormat::of(Path::new("a.Map")), Some(MapFormat::MovingAi));
        assert_eq!(MapFormat::of(Path::new("a.pgm")), None);
        assert_eq!(MapFormat::of(Path::new("yaml")), None);
    }

    #[test]
    fn each_refusal_names_the_file_and_value() {
        let dir = tempfile::tempdir().expect("dir");
        let limits = MapLimits::default();
        let g = movingai(dir.path());
        let grid = load_map_file(&g, Some(0.5), &limits).expect("grid");
        assert_eq!(
            (grid.width(), grid.height(), grid.resolution_m()),
            (2, 1, 0.5)
        );
        let e = load_map_file(&g, None, &limits).unwrap_err();
        assert!(matches!(e, MapError::ResolutionMissing { .. }), "{e}");
        assert!(e.to_string().contains("g.MAP"), "{e}");
        for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = load_map_file(&g, Some(r), &limits).unwrap_err();
            assert!(matches!(e, MapError::BadResolution { .. }), "{e}");
            assert!(e.to_string().contains(&format!("{r}")), "{e}");
        }
        // The format is told before anything is read: a missing file with a resolution for
        // a ROS map is refused for the resolution.
        let y = dir.path().join("nope.yaml");
        let e = load_map_file(&y, Some(1.0), &limits).unwrap_err();
        assert!(matches!(e, MapError::ResolutionGiven { .. }), "{e}");
        assert!(matches!(
            load_map_file(&y, None, &limits),
            Err(MapError::Io { .. })
        ));
        let e = load_map_file(&dir.path().join("m.png"), None, &limits).unwrap_err();
        assert!(matches!(e, MapError::UnknownFormat { .. }), "{e}");
        assert!(e.to_string().contains("m.png"), "{e}");
    }
}

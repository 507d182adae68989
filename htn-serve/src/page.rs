//! The mission-control page: HTML, CSS and JavaScript embedded in the binary at build
//! time (no build step, nothing fetched from elsewhere), served by the `--listen` port on
//! a plain GET. The page speaks the same protocol as a robot stack, over a WebSocket to
//! the address it was served from (docs/mission-control.md).

/// The page's files: path, content type, text.
const ASSETS: [(&str, &str, &str); 9] = [
    ("/", "text/html; charset=utf-8", include_str!("page/index.html")),
    ("/style.css", "text/css; charset=utf-8", include_str!("page/style.css")),
    ("/link.js", JS, include_str!("page/link.js")),
    ("/map.js", JS, include_str!("page/map.js")),
    ("/gantt.js", JS, include_str!("page/gantt.js")),
    ("/log.js", JS, include_str!("page/log.js")),
    ("/actions.js", JS, include_str!("page/actions.js")),
    ("/replay.js", JS, include_str!("page/replay.js")),
    ("/main.js", JS, include_str!("page/main.js")),
];

const JS: &str = "text/javascript; charset=utf-8";

/// The content type and text of the page's file at `path` (`/`, `/map.js`...), if any.
pub fn asset(path: &str) -> Option<(&'static str, &'static str)> {
    let path = if path == "/index.html" { "/" } else { path };
    ASSETS.iter().find(|a| a.0 == path).map(|a| (a.1, a.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_names_every_script_it_is_served_with() {
        let (_, html) = asset("/").unwrap();
        for (path, kind, _) in ASSETS.iter().filter(|a| a.1 == JS) {
            assert!(html.contains(&format!("src=\"{}\"", &path[1..])), "{path} {kind}");
        }
        assert_eq!(asset("/index.html"), asset("/"));
        assert_eq!(asset("/nothing.js"), None);
    }
}

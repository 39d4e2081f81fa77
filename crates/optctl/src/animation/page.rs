//! Assembling animation.html: the page template, the vendored three.js modules (MIT,
//! assets/three/LICENSE) and the page's own module, all embedded in the binary, inlined as
//! `<script type="text/plain">` blocks that the page turns into blob URLs named by an import
//! map, and the run's data as a JSON block. Nothing is fetched when the page opens.

/// three.js 0.179.1 (npm `three`, MIT): the core and module builds, the loaders for STL,
/// OBJ and Collada (with the TGA loader Collada imports) and the orbit controls.
const MODULES: [(&str, &str); 7] = [
    (
        "three/core",
        include_str!("../../assets/three/three.core.min.js"),
    ),
    (
        "three",
        include_str!("../../assets/three/three.module.min.js"),
    ),
    (
        "three/addons/controls/OrbitControls.js",
        include_str!("../../assets/three/OrbitControls.js"),
    ),
    (
        "three/addons/loaders/TGALoader.js",
        include_str!("../../assets/three/TGALoader.js"),
    ),
    (
        "three/addons/loaders/STLLoader.js",
        include_str!("../../assets/three/STLLoader.js"),
    ),
    (
        "three/addons/loaders/OBJLoader.js",
        include_str!("../../assets/three/OBJLoader.js"),
    ),
    (
        "three/addons/loaders/ColladaLoader.js",
        include_str!("../../assets/three/ColladaLoader.js"),
    ),
];
const TEMPLATE: &str = include_str!("../../assets/animation/page.html");
const APP: &str = include_str!("../../assets/animation/app.js");
/// The license of the embedded three.js, written into the page.
const THREE_LICENSE: &str = include_str!("../../assets/three/LICENSE");

/// Text that may sit inside a `<script>` element: `</script` cannot close it early.
fn script_safe(text: &str) -> String {
    text.replace("</script", "<\\/script")
        .replace("</SCRIPT", "<\\/SCRIPT")
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The page for `title` with the run's data `data` (a JSON document).
pub fn page(title: &str, data: &serde_json::Value) -> String {
    let mut modules = String::new();
    modules.push_str("<!-- three.js (https://threejs.org), embedded under its license:\n");
    modules.push_str(&THREE_LICENSE.replace("--", "- -"));
    modules.push_str("-->\n");
    for (k, (name, source)) in MODULES.iter().enumerate() {
        // Relative imports between the vendored files become the import map's names.
        let source = source
            .replace("from\"./three.core.min.js\"", "from\"three/core\"")
            .replace(
                "'../loaders/TGALoader.js'",
                "'three/addons/loaders/TGALoader.js'",
            );
        modules.push_str(&format!(
            "<script type=\"text/plain\" id=\"optctl-m{k}\" data-module=\"{name}\">\n{}\n</script>\n",
            script_safe(&source)
        ));
    }
    modules.push_str(&format!(
        "<script type=\"text/plain\" id=\"optctl-app\">\n{}\n</script>\n",
        script_safe(APP)
    ));
    let json = data.to_string().replace("</", "<\\/");
    // The data and modules go in last: their text is never searched for placeholders.
    let head = TEMPLATE.replace("__TITLE__", &html_escape(title));
    let (before_data, after_data) = head.split_once("__DATA__").unwrap_or((&head, ""));
    let (before_modules, rest) = after_data
        .split_once("__MODULES__")
        .unwrap_or((after_data, ""));
    let mut out = String::with_capacity(head.len() + json.len() + modules.len());
    out.push_str(before_data);
    out.push_str(&json);
    out.push_str(before_modules);
    out.push_str(&modules);
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_embeds_modules_and_data_safely() {
        let p = page("a <b>", &serde_json::json!({ "name": "</script><x>" }));
        assert!(p.contains("<title>optctl: a &lt;b&gt;</title>"));
        assert!(p.contains(r#"{"name":"<\/script><x>"}"#));
        // Every vendored module is inlined once, and the relative imports are mapped.
        assert_eq!(p.matches("data-module=").count(), MODULES.len());
        assert!(!p.contains("./three.core.min.js"));
        assert!(!p.contains("'../loaders/TGALoader.js'"));
        // Only the template's own script elements close (7 modules, app, data, loader).
        assert_eq!(p.matches("</script>").count(), MODULES.len() + 3);
    }
}

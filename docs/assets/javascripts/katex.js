// Render the equations that pymdownx.arithmatex marked (generic mode: \( \) inline, \[ \] display) with
// the vendored KaTeX, on every page load and on the instant navigation of mkdocs-material (document$).
document$.subscribe(({ body }) => {
  renderMathInElement(body, {
    delimiters: [
      { left: "\\(", right: "\\)", display: false },
      { left: "\\[", right: "\\]", display: true },
    ],
    throwOnError: false,
  })
})

// Making SVG elements, for the page's modules that draw on the canvas's handle layer.

export const SVG_NS = "http://www.w3.org/2000/svg";

/** A new SVG element ``name`` with ``attrs``, appended to ``parent``. */
export function el(name, attrs, parent) {
  const node = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  parent.append(node);
  return node;
}

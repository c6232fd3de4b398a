#pragma once
// A strict reader of Wavefront OBJ files, used by loadMesh in place of assimp's. assimp 5.2
// reads OBJ coordinates into float (a unit model 1e6 from the origin comes out on a grid of
// 0.0625), reads "0x10" as 0 and "1,5" as 1.5, refuses a face line that ends in a comment
// ("Invalid face index"), takes any line starting with 'f' for a face and misreads vertex
// lines of 5 or 7 numbers. This reader keeps double precision and names the file and line
// of what is wrong.
#include <string>

#include <cdist/mesh.hpp>

namespace cdist::detail {

/// Parses `text`, the whole of the OBJ file `path`. What it takes:
///  - `v x y z`, `v x y z w` (the point x/w, y/w, z/w, as assimp reads it) or `v x y z r g b`
///    (a colour, ignored);
///  - `f`, `l` and `p` statements: corners `v`, `v/vt`, `v//vn` or `v/vt/vn`, 1-based or
///    negative (relative to the vertices read so far); a face needs 3 corners and is fanned
///    into triangles, a line 2 and a point 1 (they add vertices, no triangle);
///  - `#` comments; a `\` at the end of a line (not in a comment) continues the statement on
///    the next line, the two joined by a blank (errors in it name its first line); LF, CRLF
///    and CR line ends;
///  - the statements that carry no geometry (`vt`, `vn`, `vp`, `o`, `g`, `s`, `mtllib`,
///    `usemtl`, free-form curves and surfaces, ...), whose values are not checked.
/// When the file has an `f`, `l` or `p` statement, only the vertices they use are kept (as
/// assimp keeps only those), in file order; a file of vertices alone is a point set.
/// @throws Error UnreadableFile, naming `path` and the line: a word that is not a number, a
///   corner index of 0 or beyond the vertices read so far, a statement OBJ does not define
///   (the superseded `bsp`, `bzp`, `cdc`, `cdp`, `res` included), a binary byte;
///   NonFiniteValue: a NaN or infinite coordinate or weight, or w = 0.
Mesh readObj(const std::string& path, const std::string& text);

}  // namespace cdist::detail

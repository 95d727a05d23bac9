# usage2man.awk - one `oneaxis COMMAND --help` text into man(7) source (tools/dist/mkman.sh).
# POSIX awk (Debian's mawk). The help text's shapes, as the commands print them:
#   usage: oneaxis CMD ARGS...          a synopsis; more lines indented by 4+ spaces continue it,
#          oneaxis CMD OTHER ARGS...    or start another form when they begin with "oneaxis "
#   --opt VALUE   what it does          (indent 2) an option: the words up to two spaces, then help
#                 more help             (indent 4+) continues the option's help
#   other text                          (indent 2) a paragraph
# With -v mode=commands: the `oneaxis --help` list ("  NAME  summary" after "commands:") as .TP.

# roff-safe text: backslash, minus signs (so "--opt" renders and copies as typed), a leading
# control character.
function esc(s) {
    gsub(/\\/, "\\e", s)
    gsub(/-/, "\\-", s)
    if (s ~ /^[.']/) s = "\\&" s
    return s
}
# A synopsis: "oneaxis CMD" in bold, the rest as typed; the spaces inside each innermost
# [ ... ] of up to 40 characters unbreakable, so the page breaks lines between options rather than inside one.
function synopsis(s,    head, rest, out, grp) {
    head = s; rest = ""
    if (match(s, /^oneaxis [a-z0-9]+/)) { head = substr(s, 1, RLENGTH); rest = substr(s, RLENGTH + 1) }
    else if (match(s, /^oneaxis/)) { head = "oneaxis"; rest = substr(s, 8) }
    out = ""
    rest = esc(rest)
    while (match(rest, /\[[^][]*\]/)) {
        grp = substr(rest, RSTART, RLENGTH)
        if (RLENGTH <= 40) gsub(/ /, "\\ ", grp) # a long group (a sentence in brackets) may break
        out = out substr(rest, 1, RSTART - 1) grp
        rest = substr(rest, RSTART + RLENGTH)
    }
    print ".PP"
    print ".in +4n"
    print ".ti -4n"
    print "\\fB" esc(head) "\\fR" out rest
    print ".in"
}
# An option's tag: the words that start with "-" in bold, their values in italics.
function tag(s,    n, w, i, out) {
    n = split(s, w, / /)
    out = ""
    for (i = 1; i <= n; i++) {
        if (w[i] == "") continue
        out = out (out == "" ? "" : " ") (w[i] ~ /^-/ ? "\\fB" esc(w[i]) "\\fR" : "\\fI" esc(w[i]) "\\fR")
    }
    return out
}
function indent(s) { match(s, /^ */); return RLENGTH }

BEGIN { state = "none"; syn = "" }

mode == "commands" {
    if ($0 ~ /^commands:/) { inlist = 1; next }
    if (inlist && match($0, /^  [a-z0-9]+ +/)) {
        name = $1
        sub(/^  [a-z0-9]+ +/, "")
        print ".TP 10"
        print "\\fB" esc(name) "\\fR"
        print esc($0)
    }
    next
}

function flush_syn() { if (syn != "") { synopsis(syn); syn = "" } }

{
    line = $0
    sub(/[ \t\r]+$/, "", line)
    ind = indent(line)
    text = substr(line, ind + 1)
    if (text == "") { flush_syn(); state = "none"; next }
    if (line ~ /^usage: /) {
        flush_syn()
        syn = substr(line, 8); state = "syn"; next
    }
    if (state == "syn" && ind >= 4) {
        if (text ~ /^oneaxis /) { flush_syn(); syn = text } else { syn = syn " " text }
        next
    }
    flush_syn()
    if (ind >= 4 && (state == "opt" || state == "para")) { print esc(text); next }
    if (text ~ /^-/) {
        # the option's words end at the first run of two or more spaces
        if (match(text, /  +/)) { t = substr(text, 1, RSTART - 1); d = substr(text, RSTART + RLENGTH) }
        else { t = text; d = "" }
        print ".TP"
        print tag(t)
        if (d != "") print esc(d)
        state = "opt"
        next
    }
    if (state != "para") print ".PP"
    print esc(text)
    state = "para"
}

END { flush_syn() }

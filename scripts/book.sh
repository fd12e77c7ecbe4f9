#!/usr/bin/env bash
# The user guide, the mdBook in docs/book (mdbook and mdbook-linkcheck: `scripts/setup.sh book`).
#
#   scripts/book.sh check   the test command's step (scripts/test.sh, after `cargo doc`): the book built
#                           with mdbook-linkcheck (links between chapters and to the book's files), each
#                           rustdoc link naming a page `cargo doc` wrote, and each repository path the
#                           book names existing (its settings table is checked, and written, by
#                           `cargo test --test generated`)
#   scripts/book.sh serve   the book and the rustdoc into web/book/ and web/doc/ (git-ignored), which
#                           scripts/serve.sh serves beside the page at /book/ and /doc/
set -euo pipefail
cd "$(dirname "$0")/.."

src=docs/book/src

check() {
    local bad=0 link path
    mdbook build docs/book

    # The rustdoc links leave the book (../doc/…, served beside it), so the link check leaves them
    # out (book.toml); they must name a page of target/doc.
    for link in $(grep -oh '](\.\./doc/[^)#]*' "$src"/*.md | sed 's/^](\.\.\///' | sort -u); do
        if [ ! -f "target/$link" ]; then
            echo "book.sh: the rustdoc link ../$link names no page of target/doc" >&2
            bad=1
        fi
    done

    # Repository paths the book names (`examples/firmware/avr`, crate/src/body.rs, …) must exist, or
    # be what a build writes (git-ignored: web/pkg/, web/app.js, …).
    while read -r path; do
        if ! compgen -G "$path" >/dev/null && ! git check-ignore -q "$path"; then
            echo "book.sh: the book names $path, which is not in the repository" >&2
            bad=1
        fi
    done < <(grep -ohE '(^|[ (`])(crate|examples|tests|scripts|web|docs|fuzz|bench|\.ci)/[][A-Za-z0-9_./*<>{},-]*' \
        "$src"/*.md | sed -E 's/^[ (`]//; s/[.,]+$//' | sort -u)
    return "$bad"
}

serve() {
    mdbook build docs/book
    cargo doc --locked --no-deps --quiet -p zmpwalk -p zmpwalk-physics
    rm -rf web/book web/doc
    cp -r target/book/html web/book
    cp -r target/doc web/doc
}

case "${1:-}" in
    check) check ;;
    serve) serve ;;
    *) echo "usage: scripts/book.sh check|serve" >&2; exit 2 ;;
esac

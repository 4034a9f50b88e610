" Vim syntax file
" Language:    Improv (Perlin & Goldberg's scripting language for interactive actors; docs/LANGUAGE.md)
" Filenames:   *.improv
"
" Install: copy this file to ~/.vim/syntax/improv.vim (Neovim: ~/.config/nvim/syntax/improv.vim)
" and have *.improv files detected, e.g. with this line in ~/.vim/ftdetect/improv.vim
" (Neovim: ~/.config/nvim/ftdetect/improv.vim) or in your vimrc:
"
"   autocmd BufRead,BufNewFile *.improv setfiletype improv
"
" The same categories as editors/improv.tmLanguage.json. Keywords are case-insensitive; part
" names, DOFs and the interpolants' words are not. Checked by tests/editors/grammar.test.mjs.

if exists('b:current_syntax')
  finish
endif

let s:cpo_save = &cpo
set cpo&vim

" Words as the lexer reads them: letters, digits and _ (doesn't, his/her and PART.x below).
syn iskeyword @,48-57,_

syn case ignore
syn keyword improvDeclaration define include
syn keyword improvStorage     action actions script scripts group rule decision_rule
syn keyword improvStorage     subset actor prop place buffer model
syn match   improvStorage     "\c\<decision\>\%(\s*-\s*rule\>\)\="
syn keyword improvControl     do wait until continue repeat choose from based if then else otherwise
syn keyword improvControl     set cue say show hide steer take drop
syn keyword improvLogical     and or not
syn keyword improvComparison  is does equal equals greater less than within above below between
syn match   improvComparison  "\c\<doesn['’]t\>"
syn keyword improvLanguageVar me my it its her their player everyone others current
syn match   improvLanguageVar "\c\<his\>\%(/her\>\)\="
syn keyword improvBoolean     true false yes no done
syn keyword improvUnit        second seconds minute minutes
syn keyword improvKeyword     of on at to toward towards for with by starts uses controlled user
syn keyword improvKeyword     part deform size shape color tempo transition lasts moves turns speed
syn keyword improvKeyword     location factor influence scale except entire button slider choice held

syn case match
" The interpolants: noise N0…N9, t, pi and the built-in functions (which touch their parenthesis).
syn keyword improvNoise       N0 N1 N2 N3 N4 N5 N6 N7 N8 N9
syn keyword improvTime        t
syn keyword improvPi          pi
syn match   improvFunction    "\<\%(sin\|cos\|abs\|min\|max\|clamp\)\ze("

" The built-in humanoid's parts and deformations, an upper-case word followed by a number (the
" start of a part line), and a part's DOF (the .pitch of R_UP_ARM.pitch; .roll .yaw .x .y .z).
syn keyword improvPart        PELVIS CHEST NECK HEAD R_UP_ARM R_LO_ARM R_HAND L_UP_ARM L_LO_ARM L_HAND
syn keyword improvPart        R_UP_LEG R_LO_LEG R_FOOT L_UP_LEG L_LO_LEG L_FOOT
syn keyword improvDeformation SMILE BLINK
syn match   improvPart        "\<[A-Z_][A-Z0-9_]*\>\ze\s\+[-+]\=\.\=\d"
syn match   improvDof         "\.\%(pitch\|roll\|yaw\|x\|y\|z\)\>"

" Numbers: digits with at most one point, no exponents; one running into letters is an error.
syn match   improvError       "\%(\<\d\+\%(\.\d*\)\=\|\.\d\+\)[A-Za-z0-9_.]\+"
syn match   improvNumber      "\<\d\+\%(\.\d*\)\=\%([A-Za-z0-9_.]\)\@!"
syn match   improvNumber      "\.\d\+\%([A-Za-z0-9_.]\)\@!"

syn match   improvOperator    "[-+*/:]"
syn match   improvBraces      "[{}]"

" Quoted names and texts end on their line; one that does not is an error up to the line's end
" (the match comes after the region: of two items starting at one column, the last defined wins).
syn region  improvString      start=+["“”]+ skip=+\\["\\]+ end=+["“”]+ end=+$+ oneline contains=improvEscape
syn match   improvEscape      +\\["\\]+ contained
syn match   improvUnterminated +["“”]\%(\\["\\]\|[^"“”\\]\|\\\)*$+

syn match   improvComment     "--.*$" contains=@Spell

hi def link improvDeclaration  Include
hi def link improvStorage      StorageClass
hi def link improvControl      Conditional
hi def link improvLogical      Operator
hi def link improvComparison   Operator
hi def link improvLanguageVar  Identifier
hi def link improvBoolean      Boolean
hi def link improvUnit         Type
hi def link improvKeyword      Keyword
hi def link improvNoise        Function
hi def link improvTime         Special
hi def link improvPi           Constant
hi def link improvFunction     Function
hi def link improvPart         Constant
hi def link improvDeformation  Constant
hi def link improvDof          Constant
hi def link improvError        Error
hi def link improvNumber       Number
hi def link improvOperator     Operator
hi def link improvBraces       Delimiter
hi def link improvUnterminated Error
hi def link improvString       String
hi def link improvEscape       SpecialChar
hi def link improvComment      Comment

let b:current_syntax = 'improv'

let &cpo = s:cpo_save
unlet s:cpo_save

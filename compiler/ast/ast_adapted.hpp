// Boost.Fusion adaptation of the AST, needed only by the grammar definition.
#pragma once

#include <boost/fusion/include/adapt_struct.hpp>

#include "compiler/ast/ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Name, text)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Number, text)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Factor, signs, operand)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::PowOp, op, operand)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Power, first, rest)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::MulOp, op, operand)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Product, first, rest)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::AddOp, op, operand)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Expr, first, rest)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Call, function, args)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Index, array, index)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Branch, bound, value)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Piecewise, argument, branches, otherwise)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::ModelDecl, name)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::ImportDecl, path)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Definition, kind, name, value)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::ArrayLiteral, elements)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::ParamDecl, name, size, value)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::TableDecl, name, argument)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::Action, target, value)
BOOST_FUSION_ADAPT_STRUCT(taylorc::ast::EventDecl, name, function, direction, actions, finder)
